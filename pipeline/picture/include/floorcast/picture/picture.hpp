#pragma once
// Pictures for people (plots of scans, routes, trajectories, particle clouds) from the lean side
// of the project, which has no OpenCV: an 8-bit RGB canvas with the few drawing primitives the
// plots need, and a PNG encoder over zlib (PNG: ISO/IEC 15948, filter type 0, one IDAT).
// The map-frame plots draw in pixels; MapCanvas turns map metres into pixels (x right, y up:
// image row 0 is the top, so y is flipped once, here).
#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

#include "floorcast/core/geometry.hpp"

namespace floorcast::picture {

struct Rgb {
  std::uint8_t r = 0, g = 0, b = 0;
};

inline constexpr Rgb kWhite{255, 255, 255}, kBlack{0, 0, 0}, kGrey{160, 160, 160},
    kLightGrey{220, 220, 220}, kRed{220, 30, 30}, kGreen{20, 160, 40}, kBlue{30, 80, 220},
    kOrange{240, 140, 20}, kPurple{140, 50, 180};

class Canvas {
 public:
  // Throws unless 1 <= width, height <= 16384.
  Canvas(int width, int height, Rgb background = kWhite);
  int width() const { return width_; }
  int height() const { return height_; }
  Rgb at(int x, int y) const;     // x column, y row from the top
  void set(int x, int y, Rgb c);  // ignored outside the canvas
  void line(double x0, double y0, double x1, double y1, Rgb c, int thickness = 1);
  void disc(double cx, double cy, double radius, Rgb c);
  void circle(double cx, double cy, double radius, Rgb c);
  void rect(int x0, int y0, int x1, int y1, Rgb c);  // filled, inclusive corners
  const std::vector<std::uint8_t>& rgb() const { return rgb_; }

 private:
  int width_, height_;
  std::vector<std::uint8_t> rgb_;
};

// PNG bytes of the canvas (8-bit RGB, deflate level 6).
std::vector<std::uint8_t> encode_png(const Canvas& canvas);
// Writes the PNG atomically (temporary file + rename). Refuses a path whose extension is not
// .png, so `--png out.jpg` never writes PNG bytes under another format's name.
void write_png(const Canvas& canvas, const std::filesystem::path& path);

// A map-frame view onto a canvas: `pixels_per_m` pixels per metre, the map point `lower_left`
// at the canvas's bottom-left corner.
class MapCanvas {
 public:
  MapCanvas(Canvas& canvas, core::Vec2 lower_left, double pixels_per_m)
      : canvas_(canvas), ll_(lower_left), ppm_(pixels_per_m) {}
  // A canvas of the map rectangle [lower_left, upper_right] at most max_side pixels on its
  // longer side (at least 1 pixel per cell of `geometry` when it fits).
  static double fit_scale(core::Vec2 size_m, int max_side);
  double px(double x) const { return (x - ll_.x) * ppm_; }
  double py(double y) const { return double(canvas_.height()) - (y - ll_.y) * ppm_; }
  void line(core::Vec2 a, core::Vec2 b, Rgb c, int thickness = 1) {
    canvas_.line(px(a.x), py(a.y), px(b.x), py(b.y), c, thickness);
  }
  void disc(core::Vec2 p, double radius_px, Rgb c) { canvas_.disc(px(p.x), py(p.y), radius_px, c); }
  void circle(core::Vec2 p, double radius_px, Rgb c) {
    canvas_.circle(px(p.x), py(p.y), radius_px, c);
  }
  // An oriented pose marker: a disc and a heading tick `length_px` long.
  void pose(core::Vec2 p, double theta, Rgb c, double length_px = 8.0);
  Canvas& canvas() { return canvas_; }
  double pixels_per_m() const { return ppm_; }

 private:
  Canvas& canvas_;
  core::Vec2 ll_;
  double ppm_;
};

}  // namespace floorcast::picture
