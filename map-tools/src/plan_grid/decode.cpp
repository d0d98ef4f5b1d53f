// Step 1: the print's bytes -> darkness.
#include <algorithm>
#include <cstdint>

#include "floorcast/core/error.hpp"
#include "floorcast/core/file_io.hpp"
#include "steps.hpp"

namespace floorcast::maptools::plan_grid {

Darkness decode_darkness(const std::string& bytes, const std::string& name) {
  rosmap::DecodedImage decoded = rosmap::decode_image_checked(bytes, name);
  // A view of the decoder's buffer (rosmap::decode_image_checked returns 8 or 16 bit samples only).
  cv::Mat img(decoded.height(), decoded.width(),
              CV_MAKETYPE(decoded.bytes_per_sample() == 2 ? CV_16U : CV_8U, decoded.channels()),
              decoded.row(0), decoded.row_bytes());
  const bool gray8 = img.depth() == CV_8U && img.channels() == 1;
  if (img.depth() == CV_16U) img.convertTo(img, CV_8U, 1.0 / 257.0);

  // Darkness = 255 - the smallest colour channel: any colour that is not white paper is ink
  // (CAD programs print layers in colour; a cyan stroke has a luminance of 70 %, but its red
  // channel is 0), and for gray it is plain 255 - gray.
  // One fused pass (a 9600 x 6784 RGBA print is 260 MB: every extra pass costs).
  const int ch = img.channels();
  if (ch != 1 && ch != 3 && ch != 4) core::fail(name, ": unsupported channel count ", ch);
  // Gray images are converted in place (the decoded buffer is ours): no second image.
  Darkness out;
  out.mat = ch == 1 ? img : cv::Mat(img.rows, img.cols, CV_8UC1);
  if (gray8) out.source = std::move(decoded);
  cv::Mat& dark = out.mat;
  for (int r = 0; r < img.rows; ++r) {
    const std::uint8_t* p = img.ptr<std::uint8_t>(r);
    std::uint8_t* o = dark.ptr<std::uint8_t>(r);
    if (ch == 1) {
      for (int c = 0; c < img.cols; ++c) o[c] = std::uint8_t(255 - p[c]);
    } else if (ch == 3) {
      for (int c = 0; c < img.cols; ++c, p += 3)
        o[c] = std::uint8_t(255 - std::min(p[0], std::min(p[1], p[2])));
    } else {
      // Composite over white paper: darkness scales with alpha, so a fully transparent
      // background (whatever its colour) is paper. (d * a + 127) / 255 rounds.
      for (int c = 0; c < img.cols; ++c, p += 4) {
        const int d = 255 - std::min(p[0], std::min(p[1], p[2]));
        o[c] = std::uint8_t((d * p[3] + 127) / 255);
      }
    }
  }
  return out;
}

Darkness read_darkness(const std::filesystem::path& path) {
  // 4 GiB covers a 16384^2 RGBA image stored uncompressed; a larger file is refused unread.
  return decode_darkness(core::read_file(path, std::size_t{1} << 32), path.string());
}

}  // namespace floorcast::maptools::plan_grid
