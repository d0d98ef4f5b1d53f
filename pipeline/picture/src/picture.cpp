#include "floorcast/picture/picture.hpp"

#include <zlib.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <numbers>
#include <string_view>

#include "floorcast/core/atomic_file.hpp"
#include "floorcast/core/error.hpp"

namespace floorcast::picture {

Canvas::Canvas(int width, int height, Rgb background) : width_(width), height_(height) {
  if (width < 1 || height < 1 || width > 16384 || height > 16384)
    core::fail("picture: canvas ", width, " x ", height, " outside 1..16384 pixels per side");
  rgb_.resize(std::size_t(width) * std::size_t(height) * 3);
  for (std::size_t i = 0; i < rgb_.size(); i += 3) {
    rgb_[i] = background.r;
    rgb_[i + 1] = background.g;
    rgb_[i + 2] = background.b;
  }
}

Rgb Canvas::at(int x, int y) const {
  if (x < 0 || y < 0 || x >= width_ || y >= height_)
    core::fail("picture: pixel ", x, ",", y, " outside");
  const std::size_t i = (std::size_t(y) * std::size_t(width_) + std::size_t(x)) * 3;
  return {rgb_[i], rgb_[i + 1], rgb_[i + 2]};
}

void Canvas::set(int x, int y, Rgb c) {
  if (x < 0 || y < 0 || x >= width_ || y >= height_) return;
  const std::size_t i = (std::size_t(y) * std::size_t(width_) + std::size_t(x)) * 3;
  rgb_[i] = c.r;
  rgb_[i + 1] = c.g;
  rgb_[i + 2] = c.b;
}

void Canvas::rect(int x0, int y0, int x1, int y1, Rgb c) {
  for (int y = std::max(0, std::min(y0, y1)); y <= std::min(height_ - 1, std::max(y0, y1)); ++y)
    for (int x = std::max(0, std::min(x0, x1)); x <= std::min(width_ - 1, std::max(x0, x1)); ++x)
      set(x, y, c);
}

void Canvas::line(double x0, double y0, double x1, double y1, Rgb c, int thickness) {
  // Sampled at half-pixel steps (lines are short and few; exactness is not needed here),
  // clipped to a generous box first so a far-off end point cannot make the loop long.
  const double lim = 4.0 * std::max(width_, height_);
  if (!std::isfinite(x0 + y0 + x1 + y1)) return;
  x0 = std::clamp(x0, -lim, lim), y0 = std::clamp(y0, -lim, lim);
  x1 = std::clamp(x1, -lim, lim), y1 = std::clamp(y1, -lim, lim);
  const double len = std::hypot(x1 - x0, y1 - y0);
  const int steps = std::max(1, int(std::ceil(len * 2)));
  const double r = (thickness - 1) / 2.0;
  for (int i = 0; i <= steps; ++i) {
    const double t = double(i) / steps;
    const double x = x0 + t * (x1 - x0), y = y0 + t * (y1 - y0);
    if (thickness <= 1)
      set(int(std::floor(x)), int(std::floor(y)), c);
    else
      disc(x, y, r, c);
  }
}

void Canvas::disc(double cx, double cy, double radius, Rgb c) {
  if (!std::isfinite(cx + cy + radius)) return;
  const int r = int(std::ceil(radius));
  const int x0 = int(std::floor(cx)), y0 = int(std::floor(cy));
  if (x0 + r < 0 || y0 + r < 0 || x0 - r >= width_ || y0 - r >= height_) return;
  for (int dy = -r; dy <= r; ++dy)
    for (int dx = -r; dx <= r; ++dx)
      if (dx * dx + dy * dy <= radius * radius + 0.25) set(x0 + dx, y0 + dy, c);
}

void Canvas::circle(double cx, double cy, double radius, Rgb c) {
  if (!std::isfinite(cx + cy + radius) || radius > 4.0 * std::max(width_, height_)) return;
  const int steps = std::max(8, int(std::ceil(2 * std::numbers::pi * radius * 2)));
  for (int i = 0; i < steps; ++i) {
    const double a = 2 * std::numbers::pi * i / steps;
    set(int(std::floor(cx + radius * std::cos(a))), int(std::floor(cy + radius * std::sin(a))), c);
  }
}

namespace {

void put_u32(std::vector<std::uint8_t>& out, std::uint32_t v) {
  for (int s = 24; s >= 0; s -= 8) out.push_back(std::uint8_t(v >> s));
}

void chunk(std::vector<std::uint8_t>& out, const char type[4],
           const std::vector<std::uint8_t>& data) {
  put_u32(out, std::uint32_t(data.size()));
  const std::size_t start = out.size();
  out.insert(out.end(), type, type + 4);
  out.insert(out.end(), data.begin(), data.end());
  const uLong crc = crc32(0L, out.data() + start, uInt(out.size() - start));
  put_u32(out, std::uint32_t(crc));
}

}  // namespace

std::vector<std::uint8_t> encode_png(const Canvas& canvas) {
  const std::size_t w = std::size_t(canvas.width()), h = std::size_t(canvas.height());
  std::vector<std::uint8_t> raw;
  raw.reserve(h * (1 + 3 * w));
  for (std::size_t y = 0; y < h; ++y) {
    raw.push_back(0);  // filter type 0 (None) per scanline
    const auto* row = canvas.rgb().data() + y * w * 3;
    raw.insert(raw.end(), row, row + 3 * w);
  }
  uLongf bound = compressBound(uLong(raw.size()));
  std::vector<std::uint8_t> z(bound);
  if (compress2(z.data(), &bound, raw.data(), uLong(raw.size()), 6) != Z_OK)
    core::fail("picture: zlib could not compress the image");
  z.resize(bound);
  std::vector<std::uint8_t> out = {0x89, 'P', 'N', 'G', '\r', '\n', 0x1A, '\n'};
  std::vector<std::uint8_t> ihdr;
  put_u32(ihdr, std::uint32_t(w));
  put_u32(ihdr, std::uint32_t(h));
  ihdr.insert(ihdr.end(), {8, 2, 0, 0, 0});  // 8 bits, RGB, deflate, filter 0, no interlace
  chunk(out, "IHDR", ihdr);
  chunk(out, "IDAT", z);
  chunk(out, "IEND", {});
  return out;
}

void write_png(const Canvas& canvas, const std::filesystem::path& path) {
  std::string ext = path.extension().string();
  std::transform(ext.begin(), ext.end(), ext.begin(),
                 [](unsigned char c) { return char(std::tolower(c)); });
  if (ext != ".png")
    core::fail(path.string(), ": pictures are written as PNG; name the file *.png");
  const auto bytes = encode_png(canvas);
  core::write_file_atomically(
      path, std::string_view(reinterpret_cast<const char*>(bytes.data()), bytes.size()));
}

double MapCanvas::fit_scale(core::Vec2 size_m, int max_side) {
  const double longer = std::max(size_m.x, size_m.y);
  if (!(longer > 0) || max_side < 1) core::fail("picture: empty map extent");
  return double(max_side) / longer;
}

void MapCanvas::pose(core::Vec2 p, double theta, Rgb c, double length_px) {
  const double x = px(p.x), y = py(p.y);
  canvas_.disc(x, y, std::max(1.5, length_px / 4), c);
  canvas_.line(x, y, x + length_px * std::cos(theta), y - length_px * std::sin(theta), c, 2);
}

}  // namespace floorcast::picture
