// Step 4a: door symbols drawn in the wall colour, opened (issue 15).
//
// A plan draws a door as its leaf, a straight stroke from the hinge, and the swing arc, a quarter
// circle about the hinge from the leaf's free end to the far jamb (Neufert, Architects' Data, 4th
// ed. 2012, p. 183; ISO 128-3 / DIN 1356-1 door symbol). Drawn in the wall colour, leaf and arc
// close the doorway; this step finds them and removes their ink, so rooms connect.
//
// Leaves are straight: candidates are the ink's straight segments (a probabilistic Hough
// transform, Matas et al. 1998, on the ink pooled to about 2 cm blocks). From either end T of a
// segment, pointing along it, a hinge C = T + R u is tried for every radius R of a door leaf
// (0.45..1.35 m; past the segment's other end while the stroke goes on, and short of it, since
// the segment may run on into the jamb's end cap):
// it is a door when
//   - the quarter arc about C from T, to either side, is ink (>= 85 % of its samples),
//   - the doorway, the chord from C to the arc's other end, is paper (>= 80 %), and so is the
//     quarter disc's middle (the arc at R / 2, >= 70 %): not hatching or a filled area,
//   - C sits on a wall end: ink near C that is not the leaf.
// The leaf (T to C) and the arc are erased in a band a few pixels wide, except near C and the
// arc's far end, where the strokes meet the walls: the walls keep every pixel of their own.
#include <algorithm>
#include <cmath>
#include <numbers>
#include <opencv2/imgproc.hpp>

#include "pooling.hpp"
#include "steps.hpp"

namespace floorcast::maptools::plan_grid {
namespace {

constexpr double kMinLeafM = 0.45, kMaxLeafM = 1.35;

struct Pooled {
  const cv::Mat& m;
  // Ink within one block of (x, y) (pooled pixel coordinates).
  bool ink_near(double x, double y) const {
    const int cx = int(std::floor(x)), cy = int(std::floor(y));
    for (int dy = -1; dy <= 1; ++dy)
      for (int dx = -1; dx <= 1; ++dx) {
        const int px = cx + dx, py = cy + dy;
        if (px >= 0 && py >= 0 && px < m.cols && py < m.rows && m.at<std::uint8_t>(py, px))
          return true;
      }
    return false;
  }
  bool ink_at(double x, double y) const {
    const int px = int(std::floor(x)), py = int(std::floor(y));
    return px >= 0 && py >= 0 && px < m.cols && py < m.rows && m.at<std::uint8_t>(py, px) != 0;
  }
};

// The fraction of the quarter arc about c of radius r from direction u towards w that is ink
// (from 10 degrees on: the start is the leaf's end, ink by construction).
double arc_ink(const Pooled& p, cv::Point2d c, double r, cv::Point2d u, cv::Point2d w, bool near) {
  const int n = std::max(8, int(std::ceil(r * std::numbers::pi / 2)));
  int hit = 0, all = 0;
  for (int i = 0; i <= n; ++i) {
    const double th = (10.0 + 80.0 * i / n) * std::numbers::pi / 180.0;
    const cv::Point2d q = c + r * (std::cos(th) * u + std::sin(th) * w);
    ++all;
    hit += near ? p.ink_near(q.x, q.y) : p.ink_at(q.x, q.y);
  }
  return double(hit) / all;
}

// The fraction of the segment a + s (b - a), s in [s0, s1], that is paper.
double paper_along(const Pooled& p, cv::Point2d a, cv::Point2d b, double s0, double s1) {
  const int n = std::max(4, int(std::ceil(cv::norm(b - a) * (s1 - s0))));
  int paper = 0;
  for (int i = 0; i <= n; ++i) {
    const cv::Point2d q = a + (s0 + (s1 - s0) * i / n) * (b - a);
    paper += !p.ink_at(q.x, q.y);
  }
  return double(paper) / (n + 1);
}

// Ink within `ring` blocks of c away from the leaf's direction (more than 35 degrees off it):
// the wall whose end the hinge sits on.
bool wall_at(const Pooled& p, cv::Point2d c, cv::Point2d to_leaf, double ring) {
  for (int i = 0; i < 36; ++i) {
    const double a = i * std::numbers::pi / 18;
    const cv::Point2d d(std::cos(a), std::sin(a));
    if (d.dot(to_leaf) > std::cos(35 * std::numbers::pi / 180)) continue;
    for (double s = 1; s <= ring; s += 1)
      if (p.ink_at(c.x + s * d.x, c.y + s * d.y)) return true;
  }
  return false;
}

}  // namespace

std::vector<DoorSymbol> find_doors(const cv::Mat& ink, const Frame& fr) {
  const int f = pool_factor(fr);
  const cv::Mat pooled = pool_any(ink, f, [](std::uint8_t v) { return v != 0; });
  const Pooled p{pooled};
  const double block_m = fr.p * f;
  const double r_min = kMinLeafM / block_m, r_max = kMaxLeafM / block_m;
  // A leaf shorter than a few blocks cannot be told from a stroke's end (a print coarser than
  // 15 cm per pixel): nothing to find.
  if (r_max < 9) return {};
  std::vector<cv::Vec4i> lines;
  // Pieces of a leaf count too (the transform may split a stroke where others cross it).
  cv::HoughLinesP(pooled, lines, 1, std::numbers::pi / 180, std::max(2, int(0.2 / block_m)),
                  r_min / 2, 2);

  std::vector<DoorSymbol> doors;
  auto seen = [&](cv::Point2d c, double r) {
    for (const DoorSymbol& d : doors)
      if (cv::norm(d.hinge - c * f) < 0.2 * d.radius && std::abs(d.radius - r * f) < 0.2 * d.radius)
        return true;
    return false;
  };
  for (const cv::Vec4i& l : lines) {
    const cv::Point2d a(l[0] + 0.5, l[1] + 0.5), b(l[2] + 0.5, l[3] + 0.5);
    const double len = cv::norm(b - a);
    for (int end = 0; end < 2; ++end) {
      cv::Point2d u = ((end ? a : b) - (end ? b : a)) / len;
      // The transform's segments may stop short of a stroke's end: T walks on to the last ink.
      cv::Point2d t = end ? b : a;
      for (int k = 0; k < int(r_min) && p.ink_at(t.x - u.x, t.y - u.y); ++k) t -= u;
      // A short segment's direction is a few degrees off on the blocks: the leaf runs where the
      // ink from T runs longest (within 6 degrees).
      {
        const double a0 = std::atan2(u.y, u.x);
        int best_run = -1;
        cv::Point2d best_u = u;
        for (int k = -6; k <= 6; ++k) {
          const double ak = a0 + k * std::numbers::pi / 180;
          const cv::Point2d d(std::cos(ak), std::sin(ak));
          int run = 0;
          while (run < int(r_max) && p.ink_at(t.x + (run + 1) * d.x, t.y + (run + 1) * d.y)) ++run;
          if (run > best_run) best_run = run, best_u = d;
        }
        u = best_u;
      }
      double best_score = 0, best_r = 0;
      cv::Point2d best_w;
      for (double r = r_min; r <= r_max + 1e-9; r += 1) {
        const cv::Point2d c = t + r * u;
        if (r > len && 1.0 - paper_along(p, t, c, 0.0, 1.0) < 0.9) break;  // the leaf ends
        for (int side : {+1, -1}) {
          // w: along the wall, towards the far jamb; the arc runs from T (direction -u from C)
          // to C + r w. In arc_ink's terms: from -u towards w.
          const cv::Point2d w = side * cv::Point2d(-u.y, u.x);
          if (!p.ink_near(c.x + r * w.x, c.y + r * w.y)) continue;
          const double arc = arc_ink(p, c, r, -u, w, true);
          if (arc < 0.85 || arc <= best_score) continue;
          if (paper_along(p, c, c + r * w, 0.2, 0.8) < 0.8) continue;
          if (1.0 - arc_ink(p, c, r / 2, -u, w, false) < 0.7) continue;
          if (!wall_at(p, c, -u, 3)) continue;
          best_score = arc, best_r = r, best_w = w;
        }
      }
      if (best_r == 0) continue;
      const cv::Point2d c = t + best_r * u;
      if (seen(c, best_r)) continue;
      // Back to print pixels (block centres).
      doors.push_back({c * f, t * f, (c + best_r * best_w) * f, best_r * f});
    }
  }
  return doors;
}

int open_doors(cv::Mat& ink, const Frame& fr) {
  const std::vector<DoorSymbol> doors = find_doors(ink, fr);
  if (doors.empty()) return 0;
  const int f = pool_factor(fr);
  // The band: the strokes' width plus the pooled geometry's error (a block either way).
  const int band = 2 * f + 3, keep = band + 1;
  cv::Mat erase(ink.size(), CV_8UC1, cv::Scalar(0));
  for (const DoorSymbol& d : doors) {
    cv::line(erase, cv::Point(d.leaf_end), cv::Point(d.hinge), cv::Scalar(255), band);
    const cv::Point2d u = (d.hinge - d.leaf_end) / d.radius, w = (d.arc_end - d.hinge) / d.radius;
    std::vector<cv::Point> arc;
    const int n = std::max(16, int(d.radius));
    for (int i = 0; i <= n; ++i) {
      const double th = 0.5 * std::numbers::pi * i / n;
      arc.push_back(cv::Point(d.hinge + d.radius * (std::cos(th) * -u + std::sin(th) * w)));
    }
    cv::polylines(erase, arc, false, cv::Scalar(255), band);
  }
  for (const DoorSymbol& d : doors) {
    cv::circle(erase, cv::Point(d.hinge), keep, cv::Scalar(0), cv::FILLED);
    cv::circle(erase, cv::Point(d.arc_end), keep, cv::Scalar(0), cv::FILLED);
  }
  ink.setTo(0, erase);
  return int(doors.size());
}

}  // namespace floorcast::maptools::plan_grid
