#include "architect.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <numbers>
#include <opencv2/imgproc.hpp>

#include "floorcast/core/error.hpp"

namespace floorcast::campus {
namespace {

constexpr double kPxPerM = 100.0;  // as the clean print: 1 px = 1 cm
constexpr double kPi = std::numbers::pi;

// Geometry frame (metres, y up) -> print pixel-edge coordinates, as exports.cpp's px(to_map(g)).
core::Vec2 px(const ModuleDesign& m, core::Vec2 g) {
  const core::Vec2 map = to_map(g);
  const double hm = m.height_m + 2 * kStrokeHalfWidthM;
  return {m.margin_px[0] + map.x * kPxPerM, m.margin_px[1] + (hm - map.y) * kPxPerM};
}

// A layer's coverage (CV_32F, 0..1): strokes combine by their maximum, as the clean print's
// strokes do (exports.cpp, stroke(): the same box-filter coverage of a disc-swept segment).
void stroke(cv::Mat& cov, core::Vec2 a, core::Vec2 b, double half_width) {
  const double reach = half_width + 0.5;
  const int c0 = std::max(0, int(std::floor(std::min(a.x, b.x) - reach)));
  const int c1 = std::min(cov.cols - 1, int(std::ceil(std::max(a.x, b.x) + reach)));
  const int r0 = std::max(0, int(std::floor(std::min(a.y, b.y) - reach)));
  const int r1 = std::min(cov.rows - 1, int(std::ceil(std::max(a.y, b.y) + reach)));
  const core::Vec2 d = b - a;
  const double len2 = dot(d, d);
  for (int r = r0; r <= r1; ++r) {
    float* row = cov.ptr<float>(r);
    for (int c = c0; c <= c1; ++c) {
      const core::Vec2 p{c + 0.5, r + 0.5};
      const double t = len2 > 0 ? std::clamp(dot(p - a, d) / len2, 0.0, 1.0) : 0.0;
      const double ink = std::clamp(reach - norm(p - (a + t * d)), 0.0, 1.0);
      row[c] = std::max(row[c], float(ink));
    }
  }
}

// A polyline in the geometry frame.
void strokes(cv::Mat& cov, const ModuleDesign& m, const std::vector<core::Vec2>& pts, double hw) {
  for (std::size_t i = 0; i + 1 < pts.size(); ++i)
    stroke(cov, px(m, pts[i]), px(m, pts[i + 1]), hw);
}

// An arc around c of radius r from angle a0 to a1 (radians), 1 cm steps.
std::vector<core::Vec2> arc(core::Vec2 c, double r, double a0, double a1) {
  const int n = std::max(2, int(std::ceil(std::abs(a1 - a0) * r / 0.01)));
  std::vector<core::Vec2> out;
  for (int i = 0; i <= n; ++i) {
    const double t = a0 + (a1 - a0) * i / n;
    out.push_back({c.x + r * std::cos(t), c.y + r * std::sin(t)});
  }
  return out;
}

// Text drawn by OpenCV's anti-aliased Hershey font into the coverage at pixel (x, y) = its
// lower-left corner; rotated a quarter turn counter-clockwise when `vertical`.
// Two pixels thick, so that the strokes reach the full ink colour as a plotter's do.
void text(cv::Mat& cov, const std::string& s, cv::Point at, double scale, bool vertical = false) {
  int base = 0;
  const cv::Size sz = cv::getTextSize(s, cv::FONT_HERSHEY_SIMPLEX, scale, 2, &base);
  cv::Mat mask(sz.height + base + 4, sz.width + 4, CV_8UC1, cv::Scalar(0));
  cv::putText(mask, s, {2, sz.height + 2}, cv::FONT_HERSHEY_SIMPLEX, scale, 255, 2, cv::LINE_AA);
  if (vertical) cv::rotate(mask, mask, cv::ROTATE_90_COUNTERCLOCKWISE);
  const cv::Rect box(at.x, at.y - mask.rows, mask.cols, mask.rows);
  const cv::Rect in = box & cv::Rect(0, 0, cov.cols, cov.rows);
  for (int r = in.y; r < in.y + in.height; ++r)
    for (int c = in.x; c < in.x + in.width; ++c)
      cov.at<float>(r, c) =
          std::max(cov.at<float>(r, c), mask.at<std::uint8_t>(r - box.y, c - box.x) / 255.0f);
}

struct Box {
  double x0, y0, x1, y1;
  bool overlaps(const Box& o, double gap) const {
    return x0 < o.x1 + gap && o.x0 < x1 + gap && y0 < o.y1 + gap && o.y0 < y1 + gap;
  }
};

Box box_of(const BulgeRing& r) {
  Box b{1e18, 1e18, -1e18, -1e18};
  for (core::Vec2 v : flatten(r, 0.05)) {
    b.x0 = std::min(b.x0, v.x), b.y0 = std::min(b.y0, v.y);
    b.x1 = std::max(b.x1, v.x), b.y1 = std::max(b.y1, v.y);
  }
  return b;
}

// Whether the box lies in free space `margin` from the walls (sampled every 10 cm) and clear of
// the boxes already placed.
bool box_free(const RectilinearPlan& plan, const Box& b, double margin,
              const std::vector<Box>& taken, double gap) {
  for (const Box& t : taken)
    if (b.overlaps(t, gap)) return false;
  const int nx = std::max(1, int(std::ceil((b.x1 - b.x0) / 0.1)));
  const int ny = std::max(1, int(std::ceil((b.y1 - b.y0) / 0.1)));
  for (int j = 0; j <= ny; ++j)
    for (int i = 0; i <= nx; ++i)
      if (!plan.is_free({b.x0 + (b.x1 - b.x0) * i / nx, b.y0 + (b.y1 - b.y0) * j / ny}, margin))
        return false;
  return true;
}

std::string fixed2(double v) {
  char b[32];
  std::snprintf(b, sizeof b, "%.2f", v);
  return b;
}

}  // namespace

std::string InkRgb::hex() const {
  char s[8];
  std::snprintf(s, sizeof s, "#%02x%02x%02x", r, g, b);
  return s;
}

const char* layer_name(ArchLayer l) {
  static const char* const kNames[] = {"dimensions", "text", "furniture", "doors", "walls"};
  return kNames[int(l)];
}

ArchPalette arch_palette(const ModuleDesign& m) {
  static const InkRgb kWalls[3] = {{0x20, 0x20, 0x20}, {0x1e, 0x3c, 0xa0}, {0x7a, 0x3b, 0x10}};
  ArchPalette p;
  p.ink[std::size_t(ArchLayer::Dimensions)] = {0x00, 0xa0, 0xb0};
  p.ink[std::size_t(ArchLayer::Text)] = {0xa0, 0x20, 0xa0};
  p.ink[std::size_t(ArchLayer::Furniture)] = {0x10, 0x90, 0x10};
  p.ink[std::size_t(ArchLayer::Doors)] = {0xd0, 0x10, 0x10};
  p.ink[std::size_t(ArchLayer::Walls)] = kWalls[m.id % 3];
  return p;
}

cv::Mat render_architect_print(const ModuleDesign& m, const RectilinearPlan& plan,
                               const cv::Mat& clean, Rng& rng, bool doors_in_wall_colour) {
  if (clean.type() != CV_8UC1) core::fail("campus-gen: the clean print must be 8-bit gray");
  std::array<cv::Mat, kArchLayers> cov;
  for (cv::Mat& c : cov) c = cv::Mat(clean.size(), CV_32FC1, cv::Scalar(0));
  auto layer = [&](ArchLayer l) -> cv::Mat& { return cov[std::size_t(l)]; };
  // Walls: the clean print's darkness is the wall layer's coverage, stroke for stroke.
  clean.convertTo(layer(ArchLayer::Walls), CV_32F, -1.0 / 255.0, 1.0);

  // Doors: openings up to 1.25 m get one leaf, up to 2.45 m a pair; wider ones are passages.
  // The leaf stands open at 90 degrees on the side with room for it, the arc sweeps to the
  // closed position (the opening's far jamb). Their boxes keep furniture and labels away.
  std::vector<Box> taken;
  for (const Opening& o : m.openings) {
    const double w = o.b - o.a;
    if (w > 2.45) continue;
    const bool pair = w > 1.25;
    const double leaf = pair ? w / 2 : w;
    for (int side : {+1, -1}) {
      const double face = side > 0 ? o.hi : o.lo;
      // (u along the wall, v across it) -> geometry frame.
      auto at = [&](double u, double v) {
        return o.horizontal ? core::Vec2{u, v} : core::Vec2{v, u};
      };
      const double v0 = face + side * 0.05, v1 = face + side * leaf;
      const core::Vec2 p0 = at(o.a + 0.05, std::min(v0, v1)), p1 = at(o.b - 0.05, std::max(v0, v1));
      const Box swing{std::min(p0.x, p1.x), std::min(p0.y, p1.y), std::max(p0.x, p1.x),
                      std::max(p0.y, p1.y)};
      if (!box_free(plan, swing, 0.0, {}, 0)) continue;
      bool clear = true;
      for (const BulgeRing& r : m.curved) clear = clear && !swing.overlaps(box_of(r), 0.05);
      if (!clear) continue;
      taken.push_back(swing);
      // Angles in the (u, v) plane: along the wall is 0 (u), across it is side * 90 degrees.
      cv::Mat& pen = layer(doors_in_wall_colour ? ArchLayer::Walls : ArchLayer::Doors);
      auto draw_leaf = [&](double hinge_u, double dir) {  // dir: +1 closes towards +u
        const core::Vec2 h = at(hinge_u, face);
        strokes(pen, m, {h, at(hinge_u, face + side * leaf)}, 1.0);
        std::vector<core::Vec2> a;
        // Drawn for side +1 (v >= 0) and mirrored across the wall's face for side -1.
        for (core::Vec2 q : arc({0, 0}, leaf, dir > 0 ? 0 : kPi, kPi / 2))
          a.push_back(at(hinge_u + q.x, face + side * q.y));
        strokes(pen, m, a, 0.6);
      };
      draw_leaf(o.a, +1);
      if (pair) draw_leaf(o.b, -1);
      break;
    }
  }
  for (const BulgeRing& r : m.curved) taken.push_back(box_of(r));

  // Furniture: desks with a chair, and round tables, where they fit 0.3 m from the walls.
  const double area = m.width_m * m.height_m;
  const int wanted = std::min(80, int(area / 10.0));
  for (int k = 0, tries = 0; k < wanted && tries < 4000; ++tries) {
    const core::Vec2 c{rng.uniform(0, m.width_m), rng.uniform(0, m.height_m)};
    const int kind = rng.below(3);
    const bool turned = rng.below(2) == 1;
    const double hw = kind == 2 ? 0.45 : (turned ? 0.35 : 0.7);
    const double hh = kind == 2 ? 0.45 : (turned ? 0.7 : 0.35);
    const Box b{c.x - hw, c.y - hh, c.x + hw, c.y + hh};
    if (!box_free(plan, b, 0.3, taken, 0.2)) continue;
    taken.push_back(b);
    cv::Mat& f = layer(ArchLayer::Furniture);
    if (kind == 2) {
      strokes(f, m, arc(c, 0.45, 0, 2 * kPi), 0.8);
    } else {
      strokes(f, m, {{b.x0, b.y0}, {b.x1, b.y0}, {b.x1, b.y1}, {b.x0, b.y1}, {b.x0, b.y0}}, 0.8);
      // The chair: a small square in front of the desk's long side.
      const core::Vec2 s = turned ? core::Vec2{b.x1 - 0.1, c.y} : core::Vec2{c.x, b.y1 - 0.1};
      strokes(f, m,
              {{s.x - 0.2, s.y - 0.2},
               {s.x + 0.2 - (turned ? 0.2 : 0), s.y - 0.2},
               {s.x + 0.2 - (turned ? 0.2 : 0), s.y + 0.2 - (turned ? 0 : 0.2)},
               {s.x - 0.2, s.y + 0.2 - (turned ? 0 : 0.2)},
               {s.x - 0.2, s.y - 0.2}},
              0.6);
    }
    ++k;
  }

  // Room labels: "R f.nn" and the module's name, in free places clear of furniture and doors.
  const int labels = std::min(24, std::max(2, int(area / 60.0)));
  for (int k = 0, tries = 0; k < labels && tries < 4000; ++tries) {
    const std::string s =
        k == 0 ? m.name : "R " + std::to_string(m.floor) + "." + std::to_string(10 + 3 * k + m.id);
    int base = 0;
    const cv::Size sz = cv::getTextSize(s, cv::FONT_HERSHEY_SIMPLEX, 0.8, 2, &base);
    const core::Vec2 c{rng.uniform(0, m.width_m), rng.uniform(0, m.height_m)};
    const Box b{c.x, c.y, c.x + (sz.width + 4) / kPxPerM, c.y + (sz.height + base + 4) / kPxPerM};
    if (!box_free(plan, b, 0.25, taken, 0.1)) continue;
    taken.push_back(b);
    const core::Vec2 p = px(m, {b.x0, b.y0});
    text(layer(ArchLayer::Text), s, {int(p.x), int(p.y)}, 0.8);
    ++k;
  }

  // Dimension lines in the margin, where it has room (the bottom or else the top, the left or
  // else the right): the outer faces, slash ticks, extension lines stopping 8 cm short of the
  // drawing, the length.
  {
    cv::Mat& d = layer(ArchLayer::Dimensions);
    const double off = 0.25, W = m.width_m, H = m.height_m;
    const int room = 50;
    if (m.margin_px[3] >= room || m.margin_px[1] >= room) {
      const bool bottom = m.margin_px[3] >= room;
      const double face = bottom ? 0 : H, s = bottom ? -1 : 1, y = face + s * off;
      strokes(d, m, {{0, y}, {W, y}}, 0.5);
      for (double x : {0.0, W}) {
        strokes(d, m, {{x, face + s * 0.08}, {x, y + s * 0.06}}, 0.5);
        strokes(d, m, {{x - 0.06, y - 0.06}, {x + 0.06, y + 0.06}}, 0.5);
      }
      const core::Vec2 t = px(m, {W / 2 - 0.2, bottom ? y - 0.17 : y + 0.05});
      text(d, fixed2(W), {int(t.x), int(t.y)}, 0.4);
    }
    if (m.margin_px[0] >= room || m.margin_px[2] >= room) {
      const bool left = m.margin_px[0] >= room;
      const double face = left ? 0 : W, s = left ? -1 : 1, x = face + s * off;
      strokes(d, m, {{x, 0}, {x, H}}, 0.5);
      for (double y : {0.0, H}) {
        strokes(d, m, {{face + s * 0.08, y}, {x + s * 0.06, y}}, 0.5);
        strokes(d, m, {{x - 0.06, y - 0.06}, {x + 0.06, y + 0.06}}, 0.5);
      }
      const core::Vec2 t = px(m, {left ? x - 0.2 : x + 0.05, H / 2 - 0.2});
      text(d, fixed2(H), {int(t.x), int(t.y)}, 0.4, true);
    }
  }

  // Composite over white paper, layer over layer: c = c (1 - a) + ink a.
  const ArchPalette pal = arch_palette(m);
  cv::Mat out(clean.size(), CV_8UC3);
  for (int r = 0; r < out.rows; ++r) {
    cv::Vec3b* o = out.ptr<cv::Vec3b>(r);
    for (int c = 0; c < out.cols; ++c) {
      double rgb[3] = {255, 255, 255};
      for (int l = 0; l < kArchLayers; ++l) {
        const double a = cov[std::size_t(l)].at<float>(r, c);
        if (a <= 0) continue;
        const InkRgb& k = pal.ink[std::size_t(l)];
        rgb[0] = rgb[0] * (1 - a) + k.r * a;
        rgb[1] = rgb[1] * (1 - a) + k.g * a;
        rgb[2] = rgb[2] * (1 - a) + k.b * a;
      }
      o[c] = cv::Vec3b(std::uint8_t(std::lround(rgb[2])), std::uint8_t(std::lround(rgb[1])),
                       std::uint8_t(std::lround(rgb[0])));
    }
  }
  return out;
}

}  // namespace floorcast::campus
