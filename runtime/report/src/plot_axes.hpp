#pragma once
// Axes for the report's plots: "nice" tick steps (1, 2 or 5 times a power of ten; Heckbert,
// "Nice numbers for graph labels", Graphics Gems 1990) and a panel that maps data to pixels
// and draws its frame, grid, tick labels and title with picture's bitmap font.
#include <string>
#include <vector>

#include "floorcast/picture/picture.hpp"

namespace floorcast::report {

struct Ticks {
  double lo = 0, hi = 1, step = 1;  // lo and hi are multiples of step enclosing the data
  int decimals = 0;                 // enough to tell neighbouring ticks apart
  std::vector<double> values() const;
};
// Ticks for [lo, hi] with about `target` intervals; an empty range widens to one unit.
Ticks nice_ticks(double lo, double hi, int target = 6);
std::string tick_label(double v, int decimals);

class Panel {
 public:
  // The plot area is the canvas rectangle [x0, x1] x [y0, y1] (pixels, y down).
  Panel(picture::Canvas& canvas, int x0, int y0, int x1, int y1, Ticks x, Ticks y)
      : c_(canvas), x0_(x0), y0_(y0), x1_(x1), y1_(y1), x_(x), y_(y) {}
  double px(double x) const { return x0_ + (x - x_.lo) / (x_.hi - x_.lo) * (x1_ - x0_); }
  double py(double y) const { return y1_ - (y - y_.lo) / (y_.hi - y_.lo) * (y1_ - y0_); }
  // Grid lines, the frame, the tick labels (left and below) and the title above the frame.
  void draw_axes(const std::string& title, const std::string& x_label);
  void polyline(const std::vector<double>& xs, const std::vector<double>& ys, picture::Rgb c);
  // A horizontal line across the panel at y, labelled at its right end.
  void hline(double y, picture::Rgb c, const std::string& label);

 private:
  picture::Canvas& c_;
  int x0_, y0_, x1_, y1_;
  Ticks x_, y_;
};

}  // namespace floorcast::report
