#include "plot_axes.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "floorcast/picture/text.hpp"

namespace floorcast::report {

std::vector<double> Ticks::values() const {
  std::vector<double> v;
  const int n = int(std::lround((hi - lo) / step));
  for (int i = 0; i <= n; ++i) v.push_back(lo + i * step);
  return v;
}

Ticks nice_ticks(double lo, double hi, int target) {
  if (!(hi > lo)) hi = lo + 1;
  const double raw = (hi - lo) / std::max(1, target);
  const double mag = std::pow(10.0, std::floor(std::log10(raw)));
  const double f = raw / mag;
  const double step = (f <= 1 ? 1 : f <= 2 ? 2 : f <= 5 ? 5 : 10) * mag;
  Ticks t;
  t.step = step;
  t.lo = std::floor(lo / step + 1e-9) * step;
  t.hi = std::ceil(hi / step - 1e-9) * step;
  if (!(t.hi > t.lo)) t.hi = t.lo + step;
  t.decimals = std::max(0, int(std::ceil(-std::log10(step) - 1e-9)));
  return t;
}

std::string tick_label(double v, int decimals) {
  char s[48];
  if (std::abs(v) < 1e-12) v = 0;  // no "-0"
  std::snprintf(s, sizeof s, "%.*f", decimals, v);
  return s;
}

void Panel::draw_axes(const std::string& title, const std::string& x_label) {
  using namespace picture;
  for (const double v : x_.values()) c_.line(px(v), y0_, px(v), y1_, kLightGrey);
  for (const double v : y_.values()) c_.line(x0_, py(v), x1_, py(v), kLightGrey);
  c_.line(x0_, y0_, x1_, y0_, kGrey);
  c_.line(x0_, y1_, x1_, y1_, kBlack);
  c_.line(x0_, y0_, x0_, y1_, kBlack);
  c_.line(x1_, y0_, x1_, y1_, kGrey);
  for (const double v : x_.values()) {
    const std::string s = tick_label(v, x_.decimals);
    c_.line(px(v), y1_, px(v), y1_ + 3, kBlack);
    draw_text(c_, int(std::lround(px(v))) - text_width(s) / 2, y1_ + 6, s, kBlack);
  }
  for (const double v : y_.values()) {
    const std::string s = tick_label(v, y_.decimals);
    c_.line(x0_ - 3, py(v), x0_, py(v), kBlack);
    draw_text(c_, x0_ - 6 - text_width(s), int(std::lround(py(v))) - text_height() / 2, s, kBlack);
  }
  draw_text(c_, x0_, y0_ - text_height(2) - 4, title, kBlack, 2);
  if (!x_label.empty())
    draw_text(c_, x1_ - text_width(x_label), y1_ + 6 + text_height() + 4, x_label, kBlack);
}

void Panel::polyline(const std::vector<double>& xs, const std::vector<double>& ys, picture::Rgb c) {
  for (std::size_t i = 0; i + 1 < xs.size(); ++i)
    c_.line(px(xs[i]), py(std::min(ys[i], y_.hi)), px(xs[i + 1]), py(std::min(ys[i + 1], y_.hi)),
            c);
  if (xs.size() == 1) c_.disc(px(xs[0]), py(ys[0]), 1.5, c);
}

void Panel::hline(double y, picture::Rgb c, const std::string& label) {
  c_.line(x0_, py(y), x1_, py(y), c, 2);
  picture::draw_text(c_, x1_ - picture::text_width(label) - 4,
                     int(std::lround(py(y))) - picture::text_height() - 4, label, c);
}

}  // namespace floorcast::report
