#include "raster.hpp"

#include <algorithm>
#include <cstdint>
#include <opencv2/imgcodecs.hpp>

#include "floorcast/core/error.hpp"
#include "floorcast/core/file_io.hpp"
#include "floorcast/rosmap/image_decode.hpp"
#include "floorcast/rosmap/image_header.hpp"

namespace floorcast {

cv::Mat decode_darkness(const std::string& bytes, const std::string& name) {
  cv::Mat img = decode_image_checked(bytes, name);
  if (img.depth() == CV_16U) img.convertTo(img, CV_8U, 1.0 / 257.0);
  if (img.depth() != CV_8U) fail(name, ": unsupported sample type: expected 8 or 16 bit");

  // Darkness = 255 - the smallest colour channel: any colour that is not white paper is ink
  // (CAD programs print layers in colour; a cyan stroke has a luminance of 70 %, but its red
  // channel is 0), and for gray it is plain 255 - gray.
  // One fused pass (a 9600 x 6784 RGBA print is 260 MB: every extra pass costs).
  const int ch = img.channels();
  if (ch != 1 && ch != 3 && ch != 4) fail(name, ": unsupported channel count ", ch);
  // Gray images are converted in place (the decoded buffer is ours): no second image.
  cv::Mat dark = ch == 1 ? img : cv::Mat(img.rows, img.cols, CV_8UC1);
  for (int r = 0; r < img.rows; ++r) {
    const std::uint8_t* p = img.ptr<std::uint8_t>(r);
    std::uint8_t* out = dark.ptr<std::uint8_t>(r);
    if (ch == 1) {
      for (int c = 0; c < img.cols; ++c) out[c] = std::uint8_t(255 - p[c]);
    } else if (ch == 3) {
      for (int c = 0; c < img.cols; ++c, p += 3)
        out[c] = std::uint8_t(255 - std::min(p[0], std::min(p[1], p[2])));
    } else {
      // Composite over white paper: darkness scales with alpha, so a fully transparent
      // background (whatever its colour) is paper. (d * a + 127) / 255 rounds.
      for (int c = 0; c < img.cols; ++c, p += 4) {
        const int d = 255 - std::min(p[0], std::min(p[1], p[2]));
        out[c] = std::uint8_t((d * p[3] + 127) / 255);
      }
    }
  }
  return dark;
}

cv::Mat read_darkness(const std::filesystem::path& path) {
  // 4 GiB covers a 16384^2 RGBA image stored uncompressed; a larger file is refused unread.
  return decode_darkness(read_file(path, std::size_t{1} << 32), path.string());
}

}  // namespace floorcast
