#pragma once
// Test-only: the pixels of an 8-bit RGB, filter-0 PNG as picture::encode_png writes it, decoded
// by walking the chunks and inflating IDAT with zlib (not through the encoder's code).
#include <zlib.h>

#include <cstdint>
#include <stdexcept>
#include <string>
#include <vector>

namespace floorcast::console::testing {

struct DecodedPng {
  int width = 0, height = 0;
  std::vector<std::uint8_t> rgb;  // row 0 first
  std::uint8_t at(int x, int y, int channel) const {
    return rgb[(std::size_t(y) * std::size_t(width) + std::size_t(x)) * 3 + std::size_t(channel)];
  }
};

inline DecodedPng decode_png(const std::string& png) {
  auto be32 = [&](std::size_t i) {
    return std::uint32_t(std::uint8_t(png[i])) << 24 |
           std::uint32_t(std::uint8_t(png[i + 1])) << 16 |
           std::uint32_t(std::uint8_t(png[i + 2])) << 8 | std::uint8_t(png[i + 3]);
  };
  if (png.size() < 8 || png.compare(1, 3, "PNG") != 0) throw std::runtime_error("not a PNG");
  DecodedPng out;
  std::string idat;
  for (std::size_t i = 8; i + 12 <= png.size();) {
    const std::uint32_t len = be32(i);
    const std::string type = png.substr(i + 4, 4);
    if (type == "IHDR") {
      out.width = int(be32(i + 8));
      out.height = int(be32(i + 12));
    }
    if (type == "IDAT") idat += png.substr(i + 8, len);
    i += 12 + len;
  }
  std::vector<std::uint8_t> raw(std::size_t(out.height) * (1 + 3 * std::size_t(out.width)));
  uLongf n = uLongf(raw.size());
  if (uncompress(raw.data(), &n, reinterpret_cast<const Bytef*>(idat.data()), uLong(idat.size())) !=
          Z_OK ||
      n != raw.size())
    throw std::runtime_error("IDAT does not inflate to the image size");
  for (int y = 0; y < out.height; ++y) {
    const std::size_t row = std::size_t(y) * (1 + 3 * std::size_t(out.width));
    if (raw[row] != 0) throw std::runtime_error("a filter other than 0");
    out.rgb.insert(out.rgb.end(), raw.begin() + long(row + 1),
                   raw.begin() + long(row + 1 + 3 * std::size_t(out.width)));
  }
  return out;
}

}  // namespace floorcast::console::testing
