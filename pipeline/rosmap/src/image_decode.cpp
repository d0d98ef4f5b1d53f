#include "floorcast/rosmap/image_decode.hpp"

#include <opencv2/imgcodecs.hpp>

#include "floorcast/core/error.hpp"
#include "floorcast/rosmap/image_header.hpp"

namespace floorcast::rosmap {

struct DecodedImage::Pixels {
  cv::Mat mat;
};

DecodedImage decode_image_checked(const std::string& bytes, const std::string& name) {
  const ImageHeader header = probe_image_header(bytes, name);
  cv::Mat img;
  try {
    img = cv::imdecode(cv::Mat(1, int(bytes.size()), CV_8UC1, const_cast<char*>(bytes.data())),
                       cv::IMREAD_UNCHANGED);
  } catch (const cv::Exception& e) {
    core::fail(name, ": cannot decode the ", to_string(header.format), " image: ", e.what());
  }
  if (img.empty())
    core::fail(name, ": cannot decode the ", to_string(header.format),
               " image (corrupt or truncated)");
  if (img.cols != header.width || img.rows != header.height)
    core::fail(name, ": decoded ", img.cols, " x ", img.rows, " pixels, the header said ",
               header.width, " x ", header.height);
  if (img.depth() != CV_8U && img.depth() != CV_16U)
    core::fail(name, ": unsupported sample type: expected 8 or 16 bit");
  DecodedImage out;
  out.width_ = img.cols;
  out.height_ = img.rows;
  out.channels_ = img.channels();
  out.bytes_per_sample_ = int(img.elemSize1());
  out.row_bytes_ = img.step[0];
  out.data_ = img.data;
  out.pixels_ = std::make_shared<DecodedImage::Pixels>(DecodedImage::Pixels{std::move(img)});
  return out;
}

}  // namespace floorcast::rosmap
