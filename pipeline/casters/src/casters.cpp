#include "floorcast/casters/casters.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <utility>

#include "floorcast/core/error.hpp"

namespace floorcast::casters {

namespace {
constexpr double kInf = std::numeric_limits<double>::infinity();

void check_max_range(double max_range_m) {
  if (!std::isfinite(max_range_m) || max_range_m <= 0.0)
    core::fail("max range ", max_range_m, " m is invalid: expected a finite length > 0");
}
}  // namespace

double ray_box(core::Vec2 p, core::Vec2 d, core::Vec2 lo, core::Vec2 hi) {
  double t0 = 0.0, t1 = kInf;
  const double ps[2] = {p.x, p.y}, ds[2] = {d.x, d.y}, los[2] = {lo.x, lo.y}, his[2] = {hi.x, hi.y};
  for (int i = 0; i < 2; ++i) {
    if (ds[i] == 0.0) {
      if (ps[i] < los[i] || ps[i] > his[i]) return kInf;
      continue;
    }
    double a = (los[i] - ps[i]) / ds[i], b = (his[i] - ps[i]) / ds[i];
    if (a > b) std::swap(a, b);
    t0 = std::max(t0, a);
    t1 = std::min(t1, b);
  }
  // A ray that passes a corner within ~1e-12 m touches it: the bins at 45, 135, ... degrees
  // run exactly through lattice corners, and cos(pi/4) != sin(pi/4) in double must not decide.
  return t0 <= t1 + 1e-12 * (1.0 + std::abs(t1)) ? t0 : kInf;
}

double ray_segment(core::Vec2 p, core::Vec2 d, const Segment& s) {
  const core::Vec2 e = s.b - s.a, w = s.a - p;
  const double denom = cross(d, e);
  if (denom != 0.0) {
    const double t = cross(w, e) / denom, u = cross(w, d) / denom;
    return (t >= 0.0 && u >= 0.0 && u <= 1.0) ? t : kInf;
  }
  if (cross(w, d) != 0.0) return kInf;  // parallel, not on the ray's line
  const double dd = dot(d, d);
  const double ta = dot(w, d) / dd, tb = dot(s.b - p, d) / dd;
  const double hi = std::max(ta, tb);
  return hi < 0.0 ? kInf : std::max(0.0, std::min(ta, tb));
}

// ---------------------------------------------------------------------------------------------
ReferenceGridCaster::ReferenceGridCaster(const artifacts::OccupancyGrid& grid, Border border,
                                         double max_range_m)
    : grid_(grid), border_(border), max_range_m_(max_range_m) {
  check_max_range(max_range_m);
}

bool ReferenceGridCaster::blocked(int row, int col) const {
  if (!grid_.geometry().contains({row, col})) return border_ == Border::Wall;
  return blocks(grid_.at({row, col}));
}

double ReferenceGridCaster::range_m(core::Vec2 origin, double theta_rad) const {
  const core::GridGeometry& g = grid_.geometry();
  const double res = g.resolution_m();
  const core::Vec2 d{std::cos(theta_rad), std::sin(theta_rad)};
  const double step = res / 2;
  double best = kInf;
  for (long i = 0;; ++i) {
    const double ts = double(i) * step;
    if (ts > std::min(best, max_range_m_) + 3 * res) break;
    const core::CellIndex c = g.cell_of(origin + ts * d);
    for (int dr = -2; dr <= 2; ++dr)
      for (int dc = -2; dc <= 2; ++dc) {
        const core::CellIndex b{c.row + dr, c.col + dc};
        if (!blocked(b.row, b.col)) continue;
        const core::Vec2 lo = g.cell_lower_left(b);
        best = std::min(best, ray_box(origin, d, lo, lo + core::Vec2{res, res}));
      }
  }
  return std::min(best, max_range_m_);
}

// ---------------------------------------------------------------------------------------------
SegmentCaster::SegmentCaster(std::vector<Segment> segments, double max_range_m,
                             std::function<bool(core::Vec2)> is_free)
    : segments_(std::move(segments)), max_range_m_(max_range_m), is_free_(std::move(is_free)) {
  check_max_range(max_range_m);
}

double SegmentCaster::range_m(core::Vec2 origin, double theta_rad) const {
  return cast(origin, {std::cos(theta_rad), std::sin(theta_rad)});
}

double SegmentCaster::cast(core::Vec2 origin, core::Vec2 dir) const {
  if (is_free_ && !is_free_(origin)) return 0.0;
  double best = kInf;
  for (const Segment& s : segments_) best = std::min(best, ray_segment(origin, dir, s));
  return std::min(best, max_range_m_);
}

// ---------------------------------------------------------------------------------------------
GridDdaCaster::GridDdaCaster(const artifacts::OccupancyGrid& grid, Border border,
                             double max_range_m)
    : block_(grid.cells().size()),
      rows_(grid.geometry().rows()),
      cols_(grid.geometry().cols()),
      res_(grid.geometry().resolution_m()),
      origin_(grid.geometry().origin_m()),
      outside_blocks_(border == Border::Wall),
      max_range_m_(max_range_m) {
  check_max_range(max_range_m);
  for (std::size_t i = 0; i < block_.size(); ++i)
    block_[i] = blocks(artifacts::Cell(grid.cells()[i])) ? 1 : 0;
}

double GridDdaCaster::range_m(core::Vec2 origin, double theta_rad) const {
  return cast(origin, {std::cos(theta_rad), std::sin(theta_rad)});
}

double GridDdaCaster::cast(core::Vec2 origin, core::Vec2 dir) const {
  // Work in cell units: x, y are the origin's coordinates in cells, t is in cells along dir.
  const double x = (origin.x - origin_.x) / res_, y = (origin.y - origin_.y) / res_;
  const double fx = std::floor(x), fy = std::floor(y);
  // Far outside the int range: nothing a grid of <= kMaxSide cells can answer.
  if (!(std::abs(fx) < 4e6 && std::abs(fy) < 4e6))
    core::fail("ray origin (", origin.x, ", ", origin.y, ") is far outside the grid");
  int c = int(fx), r = int(fy);
  // The origin touches the closed squares of its own cell and, on a cell boundary, of the cells
  // behind that boundary.
  {
    const bool on_x = x == fx, on_y = y == fy;
    if (blocked(r, c) || (on_x && blocked(r, c - 1)) || (on_y && blocked(r - 1, c)) ||
        (on_x && on_y && blocked(r - 1, c - 1)))
      return 0.0;
  }
  const int sx = dir.x > 0 ? 1 : (dir.x < 0 ? -1 : 0);
  const int sy = dir.y > 0 ? 1 : (dir.y < 0 ? -1 : 0);
  const double inv_x = sx != 0 ? 1.0 / dir.x : 0.0, inv_y = sy != 0 ? 1.0 / dir.y : 0.0;
  // The next vertical / horizontal boundary the ray crosses (its integer coordinate).
  long bx = sx > 0 ? long(c) + 1 : long(c), by = sy > 0 ? long(r) + 1 : long(r);
  const double t_max = max_range_m_ / res_;
  for (;;) {
    const double tx = sx != 0 ? (double(bx) - x) * inv_x : kInf;
    const double ty = sy != 0 ? (double(by) - y) * inv_y : kInf;
    const double t = std::min(tx, ty);
    if (t > t_max) return max_range_m_;
    // Crossings closer than double rounding of the boundary arithmetic (1e-12 cells) are the
    // same crossing: the ray passes through the corner (45-degree bins do it exactly).
    const double tie = 1e-12 * (1.0 + t);
    if (tx < ty - tie) {
      c += sx;
      bx += sx;
      if (blocked(r, c)) return t * res_;
    } else if (ty < tx - tie) {
      r += sy;
      by += sy;
      if (blocked(r, c)) return t * res_;
    } else {
      // Through a lattice corner: the ray touches all three cells beyond it.
      if (blocked(r, c + sx) || blocked(r + sy, c) || blocked(r + sy, c + sx)) return t * res_;
      c += sx;
      r += sy;
      bx += sx;
      by += sy;
    }
    // Open border: once outside the grid and moving away from it, nothing is ever hit.
    if (!outside_blocks_ && ((c < 0 && sx <= 0) || (c >= cols_ && sx >= 0) || (r < 0 && sy <= 0) ||
                             (r >= rows_ && sy >= 0)))
      return max_range_m_;
  }
}

}  // namespace floorcast::casters
