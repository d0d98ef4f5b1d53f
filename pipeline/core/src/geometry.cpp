#include "floorcast/core/geometry.hpp"

#include "floorcast/core/error.hpp"

namespace floorcast::core {

GridGeometry::GridGeometry(int rows, int cols, double resolution_m, Vec2 origin_m)
    : rows_(rows), cols_(cols), resolution_m_(resolution_m), origin_m_(origin_m) {
  if (rows < 1 || cols < 1 || rows > kMaxSide || cols > kMaxSide)
    fail("grid size ", rows, " x ", cols, " is out of range: expected 1..", kMaxSide, " per side");
  if (cell_count() > kMaxCells)
    fail("grid size ", rows, " x ", cols, " has more than ", kMaxCells, " cells");
  if (!std::isfinite(resolution_m) || resolution_m <= 0.0)
    fail("grid resolution ", resolution_m, " m is invalid: expected a finite length > 0");
  if (!std::isfinite(origin_m.x) || !std::isfinite(origin_m.y))
    fail("grid origin (", origin_m.x, ", ", origin_m.y, ") is not finite");
}

}  // namespace floorcast::core
