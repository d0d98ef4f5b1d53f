#pragma once
// Exact 2D ray casters behind floorcast::core::RangeSource (docs/raycast.md#casters).
//
// Semantics shared by all of them: obstacles are CLOSED sets (the closed squares of blocking
// cells, or closed polygon edges), and the range from p along heading theta is the smallest
// t >= 0 with p + t (cos theta, sin theta) in an obstacle, capped at the max range. A ray that
// touches a blocking square only at a corner is stopped there; in particular a ray can never
// pass between two blocking cells that touch at a corner (the classic DDA leak).
#include <functional>
#include <vector>

#include "floorcast/artifacts/occupancy_grid.hpp"
#include "floorcast/casters/scene.hpp"
#include "floorcast/core/range_source.hpp"

namespace floorcast::casters {

// Smallest t >= 0 at which the ray p + t d (d need not be unit; t is in units of |d|) touches
// the closed axis-aligned box [lo, hi], or +inf.
double ray_box(core::Vec2 p, core::Vec2 d, core::Vec2 lo, core::Vec2 hi);
// Smallest t >= 0 at which the ray touches the closed segment s (collinear overlap included),
// or +inf.
double ray_segment(core::Vec2 p, core::Vec2 d, const Segment& s);

// The obviously-correct oracle for grids (slow: about 25 box tests per half cell of range).
// Walks sample points s_i = p + i (res / 2) d and tests every blocking closed square in the 5 x 5
// cells around each sample's cell exactly (ray_box). Why nothing is missed: a point q of the ray
// lies within res / 4 (per axis) of some sample, so cell_of(q) is within one cell of the sample's
// cell, and a closed square touching q is cell_of(q) or one of its lower/left neighbours: within
// two cells of the sample. Walking stops a cell beyond min(best hit, max range).
class ReferenceGridCaster final : public core::RangeSource {
 public:
  ReferenceGridCaster(const artifacts::OccupancyGrid& grid, Border border, double max_range_m);
  double range_m(core::Vec2 origin, double theta_rad) const override;

 private:
  bool blocked(int row, int col) const;
  const artifacts::OccupancyGrid& grid_;
  Border border_;
  double max_range_m_;
};

// The oracle for any segment set (and the polygon path's exact caster): ray vs every segment.
// O(segments) per ray. `is_free`, when given, says which origins lie in free space; others
// read 0.
class SegmentCaster final : public core::RangeSource {
 public:
  SegmentCaster(std::vector<Segment> segments, double max_range_m,
                std::function<bool(core::Vec2)> is_free = {});
  double range_m(core::Vec2 origin, double theta_rad) const override;
  // Same, with the direction given (unit vector), e.g. a table bin's precomputed cos/sin.
  double cast(core::Vec2 origin, core::Vec2 dir) const;
  const std::vector<Segment>& segments() const { return segments_; }

 private:
  std::vector<Segment> segments_;
  double max_range_m_;
  std::function<bool(core::Vec2)> is_free_;
};

// Exact grid traversal (Amanatides & Woo 1987, "A fast voxel traversal algorithm") in double,
// with the corner rule that makes it exact for closed squares: when the ray crosses a vertical
// and a horizontal cell boundary at the same t (it passes through a lattice corner), the three
// cells beyond the corner are all tested before the diagonal step, so it cannot slip between two
// blocking cells that touch at that corner. Every boundary crossing is computed from the
// boundary's own coordinate (no accumulated increments). About 2-3 ns per cell crossed; the
// Embree caster's fallback for rays it cannot settle, and a candidate table caster in itself.
class GridDdaCaster final : public core::RangeSource {
 public:
  GridDdaCaster(const artifacts::OccupancyGrid& grid, Border border, double max_range_m);
  double range_m(core::Vec2 origin, double theta_rad) const override;
  double cast(core::Vec2 origin, core::Vec2 dir) const;

 private:
  bool blocked(int row, int col) const {
    if (row < 0 || row >= rows_ || col < 0 || col >= cols_) return outside_blocks_;
    return block_[std::size_t(row) * std::size_t(cols_) + std::size_t(col)] != 0;
  }
  std::vector<std::uint8_t> block_;
  int rows_, cols_;
  double res_;
  core::Vec2 origin_;
  bool outside_blocks_;
  double max_range_m_;
};

}  // namespace floorcast::casters
