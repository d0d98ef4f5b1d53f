#include "floorcast/casters_testing/test_maps.hpp"

#include <algorithm>
#include <cmath>
#include <random>

namespace floorcast::casters::testmaps {

artifacts::OccupancyGrid room(int rows, int cols, double res, int wall, core::Vec2 origin) {
  artifacts::OccupancyGrid g(core::GridGeometry(rows, cols, res, origin),
                             artifacts::Cell::Occupied);
  for (int r = wall; r < rows - wall; ++r)
    for (int c = wall; c < cols - wall; ++c) g.set({r, c}, artifacts::Cell::Free);
  return g;
}

namespace {
void fill_rect(artifacts::OccupancyGrid& g, int r0, int c0, int r1, int c1, artifacts::Cell v) {
  const core::GridGeometry& geo = g.geometry();
  for (int r = std::max(0, r0); r < std::min(geo.rows(), r1); ++r)
    for (int c = std::max(0, c0); c < std::min(geo.cols(), c1); ++c) g.set({r, c}, v);
}
}  // namespace

artifacts::OccupancyGrid floor_plan(int rows, int cols, double res, std::uint64_t seed) {
  std::mt19937_64 rng(seed);
  auto uni = [&](int lo, int hi) { return std::uniform_int_distribution<int>(lo, hi)(rng); };
  artifacts::OccupancyGrid g(core::GridGeometry(rows, cols, res), artifacts::Cell::Free);
  const int wall = std::max(2, rows / 250);
  // Footprint: outside the building (a notch at the top right) is unknown, fenced by a wall.
  const int notch_r = rows / 2, notch_c = cols / 2;
  fill_rect(g, notch_r, notch_c, rows, cols, artifacts::Cell::Unknown);
  fill_rect(g, notch_r - wall, notch_c - wall, rows, notch_c, artifacts::Cell::Occupied);
  fill_rect(g, notch_r - wall, notch_c - wall, notch_r, cols, artifacts::Cell::Occupied);
  // Outer walls.
  fill_rect(g, 0, 0, wall, cols, artifacts::Cell::Occupied);
  fill_rect(g, rows - wall, 0, rows, cols, artifacts::Cell::Occupied);
  fill_rect(g, 0, 0, rows, wall, artifacts::Cell::Occupied);
  fill_rect(g, 0, cols - wall, rows, cols, artifacts::Cell::Occupied);
  auto in_building = [&](int r, int c) { return !(r >= notch_r - wall && c >= notch_c - wall); };
  // Room lattice: jittered lines of walls, every wall with a door gap per room.
  const int cell = std::max(8, rows / 9);
  std::vector<int> ys, xs;
  for (int y = cell; y < rows - cell / 2; y += cell) ys.push_back(y + uni(-cell / 6, cell / 6));
  for (int x = cell; x < cols - cell / 2; x += cell) xs.push_back(x + uni(-cell / 6, cell / 6));
  const int door = std::max(3, cell / 6);
  for (int y : ys)
    for (std::size_t i = 0; i + 1 <= xs.size(); ++i) {
      const int x0 = i == 0 ? 0 : xs[i - 1], x1 = xs[i];
      fill_rect(g, y, x0, y + wall, x1 + wall, artifacts::Cell::Occupied);
      const int d = uni(x0 + wall + 1, std::max(x0 + wall + 1, x1 - door - 1));
      fill_rect(g, y, d, y + wall, d + door, artifacts::Cell::Free);
    }
  for (int x : xs)
    for (std::size_t j = 0; j + 1 <= ys.size(); ++j) {
      const int y0 = j == 0 ? 0 : ys[j - 1], y1 = ys[j];
      fill_rect(g, y0, x, y1 + wall, x + wall, artifacts::Cell::Occupied);
      const int d = uni(y0 + wall + 1, std::max(y0 + wall + 1, y1 - door - 1));
      fill_rect(g, d, x, d + door, x + wall, artifacts::Cell::Free);
    }
  // Furniture: desks and cabinets.
  const int pieces = rows * cols / 1000;
  for (int i = 0; i < pieces; ++i) {
    const int r = uni(wall, rows - 1), c = uni(wall, cols - 1);
    const int h = uni(2, std::max(3, cell / 4)), w = uni(2, std::max(3, cell / 3));
    fill_rect(g, r, c, r + h, c + w, artifacts::Cell::Occupied);
  }
  // Round pillars and diagonal walls: non-axis-aligned outlines become staircases.
  for (int i = 0; i < pieces / 8; ++i) {
    const int r0 = uni(0, rows - 1), c0 = uni(0, cols - 1), rad = uni(2, std::max(2, cell / 10));
    for (int r = r0 - rad; r <= r0 + rad; ++r)
      for (int c = c0 - rad; c <= c0 + rad; ++c)
        if ((r - r0) * (r - r0) + (c - c0) * (c - c0) <= rad * rad && g.geometry().contains({r, c}))
          g.set({r, c}, artifacts::Cell::Occupied);
  }
  for (int i = 0; i < std::max(1, rows / 100); ++i) {
    const int r0 = uni(0, rows - 1), c0 = uni(0, cols - 1), len = uni(cell / 2, cell);
    const int s = uni(0, 1) ? 1 : -1;
    for (int t = 0; t < len; ++t)
      fill_rect(g, r0 + t, c0 + s * t, r0 + t + wall, c0 + s * t + wall, artifacts::Cell::Occupied);
  }
  // Keep the notch unknown (furniture may have landed there).
  for (int r = 0; r < rows; ++r)
    for (int c = 0; c < cols; ++c)
      if (!in_building(r, c) && r >= notch_r && c >= notch_c)
        g.set({r, c}, artifacts::Cell::Unknown);
  return g;
}

artifacts::OccupancyGrid refine(const artifacts::OccupancyGrid& g, int f) {
  const core::GridGeometry& s = g.geometry();
  artifacts::OccupancyGrid out(
      core::GridGeometry(s.rows() * f, s.cols() * f, s.resolution_m() / f, s.origin_m()));
  for (int r = 0; r < s.rows() * f; ++r)
    for (int c = 0; c < s.cols() * f; ++c) out.set({r, c}, g.at({r / f, c / f}));
  return out;
}

}  // namespace floorcast::casters::testmaps
