#pragma once
// Reading image headers without decoding them, so a hostile or corrupt file that declares
// 100000 x 100000 pixels is refused before any pixel buffer is allocated. Used by every reader
// of raster input (ROS maps here, CAD prints in map-tools) before it hands the bytes to a decoder.
#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <string>
#include <string_view>

namespace floorcast::rosmap {

enum class ImageFormat { Png, Bmp, Pnm };
const char* to_string(ImageFormat f);

struct ImageHeader {
  ImageFormat format = ImageFormat::Png;
  int width = 0;
  int height = 0;
  int bit_depth = 0;  // bits per sample (PNG), bits per pixel (BMP), bits per sample (PNM)
  int channels = 0;   // as stored: 1 gray/palette/monochrome, 2 gray+alpha, 3 RGB, 4 RGBA
  bool palette = false;
};

// The largest image any floorcast reader decodes: 2^28 pixels (16384 x 16384), several times the
// largest CAD print of the building (9600 x 6784) and far below what would exhaust memory.
inline constexpr std::size_t kMaxImagePixels = std::size_t{1} << 28;
inline constexpr int kMaxImageSide = 65535;

// Parses the header of PNG, BMP or PNM (PBM/PGM/PPM) bytes. Throws floorcast::core::Error naming
// `name` when the bytes are not one of these formats, the header is truncated, a dimension is
// zero or negative, or width x height exceeds max_pixels.
ImageHeader probe_image_header(std::string_view bytes, const std::string& name,
                               std::size_t max_pixels = kMaxImagePixels);

}  // namespace floorcast::rosmap
