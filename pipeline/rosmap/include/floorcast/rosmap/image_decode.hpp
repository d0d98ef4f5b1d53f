#pragma once
// Decoding raster input safely: the header is probed first (probe_image_header refuses absurd
// sizes before any pixel buffer exists), then OpenCV decodes, and the result must have the size
// the header declared. Shared by the ROS map reader and map-tools' CAD print reader.
#include <opencv2/core.hpp>
#include <string>

namespace floorcast {

// Returns the image as stored (IMREAD_UNCHANGED: 8 or 16 bit, 1..4 channels). Throws
// floorcast::Error naming `name` when the bytes are not a supported image, are too large,
// corrupt or truncated.
cv::Mat decode_image_checked(const std::string& bytes, const std::string& name);

}  // namespace floorcast
