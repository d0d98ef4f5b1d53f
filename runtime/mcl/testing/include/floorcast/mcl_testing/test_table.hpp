#pragma once
// Test-only: synthetic occupancy grids, ray tables cast from them and simulated scans, so the
// filter's tests need neither Embree nor files. The ranges come from floorcast::casters'
// GridDdaCaster (exact grid traversal, tested against the reference caster there); the border
// of the grid is a wall.
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <vector>

#include "floorcast/artifacts/occupancy_grid.hpp"
#include "floorcast/artifacts/ray_table_view.hpp"
#include "floorcast/casters/casters.hpp"
#include "floorcast/core/geometry.hpp"
#include "floorcast/core/pose.hpp"

namespace floorcast::mcl::testing {

// occupied[linear] != 0: obstacle. Row 0 at the bottom.
struct SyntheticGrid {
  core::GridGeometry geometry;
  std::vector<std::uint8_t> occupied;

  SyntheticGrid(int rows, int cols, double res, core::Vec2 origin = {})
      : geometry(rows, cols, res, origin), occupied(std::size_t(rows) * std::size_t(cols), 0) {}
  bool occ(int row, int col) const {
    return row < 0 || col < 0 || row >= geometry.rows() || col >= geometry.cols() ||
           occupied[geometry.linear({row, col})] != 0;
  }
  void set(int row, int col, bool v = true) { occupied[geometry.linear({row, col})] = v ? 1 : 0; }
  // As an occupancy grid: occupied cells Occupied, the others Free.
  artifacts::OccupancyGrid occupancy() const {
    std::vector<std::uint8_t> cells(occupied.size());
    for (std::size_t i = 0; i < cells.size(); ++i)
      cells[i] = std::uint8_t(occupied[i] ? artifacts::Cell::Occupied : artifacts::Cell::Free);
    return artifacts::OccupancyGrid(geometry, std::move(cells));
  }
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

// The exact caster of the tests' tables and scans: raycast-gen's grid traversal
// (casters::GridDdaCaster) over the grid, the border a wall.
inline casters::GridDdaCaster exact_caster(const SyntheticGrid& g, double max_range_m) {
  return {g.occupancy(), casters::Border::Wall, max_range_m};
}

// An in-memory ray table (uint16 at range_scale_m, or uint8) cast with exact_caster from every
// free cell's centre; occupied cells are not cast (ranges 0, mask 0). `view` is the same
// artifacts::RayTableView a mapped rays.h5 gives, over this object's vectors.
struct InMemoryTable {
  std::vector<std::uint16_t> ranges;
  std::vector<std::uint8_t> u8_ranges;
  std::vector<std::uint8_t> mask;
  artifacts::RayTableView view;

  // cast: the cells to cast from (default: every non-occupied cell).
  InMemoryTable(const SyntheticGrid& g, int angle_count, double max_range_m,
                double range_scale_m = 0.001, bool as_u8 = false,
                const std::vector<std::uint8_t>* cast = nullptr)
      : view(make(g, angle_count, max_range_m, range_scale_m, as_u8, cast)) {}
  InMemoryTable(const InMemoryTable&) = delete;
  InMemoryTable& operator=(const InMemoryTable&) = delete;

 private:
  artifacts::RayTableView make(const SyntheticGrid& g, int angle_count, double max_range_m,
                               double range_scale_m, bool as_u8,
                               const std::vector<std::uint8_t>* cast) {
    const std::size_t cells = g.geometry.cell_count();
    mask.assign(cells, 0);
    if (as_u8)
      u8_ranges.assign(cells * std::size_t(angle_count), 0);
    else
      ranges.assign(cells * std::size_t(angle_count), 0);
    const core::AngleBins bins(angle_count);
    const casters::GridDdaCaster dda = exact_caster(g, max_range_m);
    for (std::size_t i = 0; i < cells; ++i) {
      if (cast ? !(*cast)[i] : g.occupied[i] != 0) continue;
      mask[i] = 1;
      const core::Vec2 c = g.geometry.cell_center(g.geometry.cell_at(i));
      for (int k = 0; k < angle_count; ++k) {
        const double r = dda.range_m(c, bins.angle(k));
        const double q = std::round(r / range_scale_m);
        if (as_u8)
          u8_ranges[i * std::size_t(angle_count) + std::size_t(k)] =
              std::uint8_t(std::min(q, 255.0));
        else
          ranges[i * std::size_t(angle_count) + std::size_t(k)] =
              std::uint16_t(std::min(q, 65535.0));
      }
    }
    if (as_u8) return {g.geometry, bins, range_scale_m, max_range_m, u8_ranges.data(), mask.data()};
    return {g.geometry, bins, range_scale_m, max_range_m, ranges.data(), mask.data()};
  }
};

// A simulated scan from pose (robot frame) with the LIDAR mounted at `mount`: n readings over
// [angle_min, angle_min + n * inc), exact ranges plus Gaussian noise of sd (0: none).
template <class Rng>
std::vector<float> simulate_scan(const SyntheticGrid& g, const core::Pose2& robot,
                                 const core::Pose2& mount, int n, double angle_min, double inc,
                                 double max_range, double sd, Rng& rng) {
  std::vector<float> out(static_cast<std::size_t>(n));
  const core::Pose2 laser = robot.compose(mount);
  const casters::GridDdaCaster dda = exact_caster(g, max_range);
  for (int i = 0; i < n; ++i) {
    double r = dda.range_m(laser.position(), laser.theta + angle_min + i * inc);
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
