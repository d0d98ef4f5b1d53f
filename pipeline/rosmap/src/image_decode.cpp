#include "floorcast/rosmap/image_decode.hpp"

#include <opencv2/imgcodecs.hpp>

#include "floorcast/core/error.hpp"
#include "floorcast/rosmap/image_header.hpp"

namespace floorcast {

cv::Mat decode_image_checked(const std::string& bytes, const std::string& name) {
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
  return img;
}

}  // namespace floorcast
