#pragma once
// Internal: decoding prints into a darkness image (OpenCV types stay inside map-tools).
#include <filesystem>
#include <opencv2/core.hpp>
#include <string>

namespace floorcast {

// Decodes PNG, BMP (including 1-bit monochrome) or PGM bytes into darkness: CV_8UC1, 0 = white
// paper, 255 = black ink. Gray, palette, RGB and RGBA are accepted, 8 or 16 bit; a transparent
// pixel is white paper (composited over white). The header is checked (floorcast::
// probe_image_header) before any pixel buffer is allocated. Errors name `name`.
cv::Mat decode_darkness(const std::string& bytes, const std::string& name);
cv::Mat read_darkness(const std::filesystem::path& path);

}  // namespace floorcast
