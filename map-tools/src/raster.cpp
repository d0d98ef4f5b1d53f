#include "raster.hpp"

#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "floorcast/core/error.hpp"
#include "floorcast/core/file_io.hpp"
#include "floorcast/rosmap/image_header.hpp"

namespace floorcast {

cv::Mat decode_darkness(const std::string& bytes, const std::string& name) {
  const ImageHeader header = probe_image_header(bytes, name);
  cv::Mat img;
  try {
    img = cv::imdecode(cv::Mat(1, int(bytes.size()), CV_8UC1, const_cast<char*>(bytes.data())),
                       cv::IMREAD_UNCHANGED);
  } catch (const cv::Exception& e) {
    fail(name, ": cannot decode the ", to_string(header.format), " image: ", e.what());
  }
  if (img.empty())
    fail(name, ": cannot decode the ", to_string(header.format), " image (corrupt or truncated)");
  if (img.cols != header.width || img.rows != header.height)
    fail(name, ": decoded ", img.cols, " x ", img.rows, " pixels, the header said ", header.width,
         " x ", header.height);
  if (img.depth() == CV_16U) img.convertTo(img, CV_8U, 1.0 / 257.0);
  if (img.depth() != CV_8U) fail(name, ": unsupported sample type: expected 8 or 16 bit");

  cv::Mat gray;
  switch (img.channels()) {
    case 1:
      gray = img;
      break;
    case 3:
      cv::cvtColor(img, gray, cv::COLOR_BGR2GRAY);
      break;
    case 4: {
      // Composite over white paper: gray' = a * gray + (1 - a) * 255, i.e. darkness scales
      // with alpha. A fully transparent background is paper.
      cv::Mat bgr;
      cv::cvtColor(img, gray, cv::COLOR_BGRA2GRAY);
      cv::Mat alpha;
      cv::extractChannel(img, alpha, 3);
      cv::Mat dark;
      cv::subtract(cv::Scalar(255), gray, dark);
      cv::multiply(dark, alpha, dark, 1.0 / 255.0);
      return dark;
    }
    default:
      fail(name, ": unsupported channel count ", img.channels());
  }
  cv::Mat dark;
  cv::subtract(cv::Scalar(255), gray, dark);
  return dark;
}

cv::Mat read_darkness(const std::filesystem::path& path) {
  // 4 GiB covers a 16384^2 RGBA image stored uncompressed; a larger file is refused unread.
  return decode_darkness(read_file(path, std::size_t{1} << 32), path.string());
}

}  // namespace floorcast
