#pragma once
// Test-only: synthetic occupancy grids and ray tables cast from them by an exact caster, so the
// filter's tests need neither Embree nor files. cast_exact() walks the cells a ray crosses
// (Amanatides & Woo 1987) and returns the distance to the boundary of the first occupied cell
// or of the grid (the border is a wall); cast_brute() intersects the ray with every occupied
// cell's square and the grid box: the obviously-correct oracle cast_exact is checked against.
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <vector>

#include "floorcast/core/geometry.hpp"
#include "floorcast/core/pose.hpp"
#include "floorcast/mcl/range_table.hpp"

namespace floorcast::mcl::testing {

// occupied[linear] != 0: obstacle. Row 0 at the bottom.
struct SyntheticGrid {
  GridGeometry geometry;
  std::vector<std::uint8_t> occupied;

  SyntheticGrid(int rows, int cols, double res, Vec2 origin = {})
      : geometry(rows, cols, res, origin), occupied(std::size_t(rows) * std::size_t(cols), 0) {}
  bool occ(int row, int col) const {
    return row < 0 || col < 0 || row >= geometry.rows() || col >= geometry.cols() ||
           occupied[geometry.linear({row, col})] != 0;
  }
  void set(int row, int col, bool v = true) { occupied[geometry.linear({row, col})] = v ? 1 : 0; }
  // Walls around the border and a filled rectangle [r0, r1] x [c0, c1].
  void box(int r0, int c0, int r1, int c1) {
    for (int r = r0; r <= r1; ++r)
      for (int c = c0; c <= c1; ++c) set(r, c);
  }
  void border() {
    box(0, 0, 0, geometry.cols() - 1);
    box(geometry.rows() - 1, 0, geometry.rows() - 1, geometry.cols() - 1);
    box(0, 0, geometry.rows() - 1, 0);
    box(0, geometry.cols() - 1, geometry.rows() - 1, geometry.cols() - 1);
  }
};

// Exact grid traversal from p along theta; distance to the first occupied cell's boundary.
inline double cast_exact(const SyntheticGrid& g, Vec2 p, double theta, double max_range) {
  const double res = g.geometry.resolution_m();
  const Vec2 o = g.geometry.origin_m();
  const double dx = std::cos(theta), dy = std::sin(theta);
  const double gx = (p.x - o.x) / res, gy = (p.y - o.y) / res;  // in cells
  int col = int(std::floor(gx)), row = int(std::floor(gy));
  if (g.occ(row, col)) return 0.0;
  const int sx = dx > 0 ? 1 : -1, sy = dy > 0 ? 1 : -1;
  const double inf = std::numeric_limits<double>::infinity();
  double tmx = dx != 0 ? ((dx > 0 ? col + 1 - gx : gx - col) / std::abs(dx)) : inf;
  double tmy = dy != 0 ? ((dy > 0 ? row + 1 - gy : gy - row) / std::abs(dy)) : inf;
  const double tdx = dx != 0 ? 1.0 / std::abs(dx) : inf, tdy = dy != 0 ? 1.0 / std::abs(dy) : inf;
  for (;;) {
    double t;
    if (tmx < tmy) {
      t = tmx;
      col += sx;
      tmx += tdx;
    } else {
      t = tmy;
      row += sy;
      tmy += tdy;
    }
    if (t * res >= max_range) return max_range;
    if (g.occ(row, col)) return t * res;
  }
}

// The oracle: ray vs every occupied square (slab test) and the grid's box.
inline double cast_brute(const SyntheticGrid& g, Vec2 p, double theta, double max_range) {
  const double dx = std::cos(theta), dy = std::sin(theta);
  auto enter = [&](double x0, double y0, double x1, double y1) {
    double t0 = -std::numeric_limits<double>::infinity(), t1 = std::numeric_limits<double>::infinity();
    auto slab = [&](double pp, double d, double lo, double hi) {
      if (d == 0) {
        if (pp < lo || pp > hi) t1 = -1;
        return;
      }
      double a = (lo - pp) / d, b = (hi - pp) / d;
      if (a > b) std::swap(a, b);
      t0 = std::max(t0, a);
      t1 = std::min(t1, b);
    };
    slab(p.x, dx, x0, x1);
    slab(p.y, dy, y0, y1);
    if (t1 < t0 || t1 < 0) return std::numeric_limits<double>::infinity();
    return std::max(t0, 0.0);
  };
  const auto& G = g.geometry;
  const Vec2 o = G.origin_m();
  // Leaving the grid box: exit distance.
  double best = std::numeric_limits<double>::infinity();
  {
    double tx = dx > 0 ? (o.x + G.width_m() - p.x) / dx : dx < 0 ? (o.x - p.x) / dx : best;
    double ty = dy > 0 ? (o.y + G.height_m() - p.y) / dy : dy < 0 ? (o.y - p.y) / dy : best;
    best = std::min(tx, ty);
  }
  for (int r = 0; r < G.rows(); ++r)
    for (int c = 0; c < G.cols(); ++c)
      if (g.occupied[G.linear({r, c})]) {
        const Vec2 ll = G.cell_lower_left({r, c});
        best = std::min(best, enter(ll.x, ll.y, ll.x + G.resolution_m(), ll.y + G.resolution_m()));
      }
  return std::min(best, max_range);
}

// An in-memory ray table (uint16 at range_scale_m) cast with cast_exact from every free cell's
// centre; occupied cells are not cast (ranges 0, mask 0).
struct InMemoryTable {
  std::vector<std::uint16_t> ranges;
  std::vector<std::uint8_t> u8_ranges;
  std::vector<std::uint8_t> mask;
  RangeTableView view;

  // cast: the cells to cast from (default: every non-occupied cell).
  InMemoryTable(const SyntheticGrid& g, int angle_count, double max_range_m,
                double range_scale_m = 0.001, bool as_u8 = false,
                const std::vector<std::uint8_t>* cast = nullptr) {
    const std::size_t cells = g.geometry.cell_count();
    mask.assign(cells, 0);
    if (as_u8) u8_ranges.assign(cells * std::size_t(angle_count), 0);
    else ranges.assign(cells * std::size_t(angle_count), 0);
    const AngleBins bins(angle_count);
    for (std::size_t i = 0; i < cells; ++i) {
      if (cast ? !(*cast)[i] : g.occupied[i] != 0) continue;
      mask[i] = 1;
      const Vec2 c = g.geometry.cell_center(g.geometry.cell_at(i));
      for (int k = 0; k < angle_count; ++k) {
        const double r = cast_exact(g, c, bins.angle(k), max_range_m);
        const double q = std::round(r / range_scale_m);
        if (as_u8) u8_ranges[i * std::size_t(angle_count) + std::size_t(k)] = std::uint8_t(std::min(q, 255.0));
        else ranges[i * std::size_t(angle_count) + std::size_t(k)] = std::uint16_t(std::min(q, 65535.0));
      }
    }
    view.geometry = g.geometry;
    view.angles = bins;
    view.range_scale_m = range_scale_m;
    view.max_range_m = max_range_m;
    view.u16 = as_u8 ? nullptr : ranges.data();
    view.u8 = as_u8 ? u8_ranges.data() : nullptr;
    view.cast_mask = mask.data();
  }
  InMemoryTable(const InMemoryTable&) = delete;
  InMemoryTable& operator=(const InMemoryTable&) = delete;
};

// A simulated scan from pose (robot frame) with the LIDAR mounted at `mount`: n readings over
// [angle_min, angle_min + n * inc), exact ranges plus Gaussian noise of sd (0: none).
template <class Rng>
std::vector<float> simulate_scan(const SyntheticGrid& g, const Pose2& robot, const Pose2& mount,
                                 int n, double angle_min, double inc, double max_range, double sd,
                                 Rng& rng) {
  std::vector<float> out(static_cast<std::size_t>(n));
  const Pose2 laser = robot.compose(mount);
  for (int i = 0; i < n; ++i) {
    double r = cast_exact(g, laser.position(), laser.theta + angle_min + i * inc, max_range);
    if (r >= max_range) {
      out[std::size_t(i)] = 0.0f;  // no return
      continue;
    }
    if (sd > 0) r += sd * rng.normal();
    out[std::size_t(i)] = float(std::max(r, 0.01));
  }
  return out;
}

}  // namespace floorcast::mcl::testing
