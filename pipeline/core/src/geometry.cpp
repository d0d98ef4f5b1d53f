#include "floorcast/core/geometry.hpp"

#include "floorcast/core/error.hpp"
#include "floorcast/core/limits.hpp"

namespace floorcast::core {

GridGeometry::GridGeometry(int rows, int cols, double resolution_m, Vec2 origin_m)
    : rows_(rows), cols_(cols), resolution_m_(resolution_m), origin_m_(origin_m) {
  if (rows < 1 || cols < 1 || rows > kMaxSide || cols > kMaxSide)
    fail("grid size ", rows, " x ", cols, " is out of range: expected 1..", kMaxSide, " per side");
  if (cell_count() > kMaxCells)
    fail("grid size ", rows, " x ", cols, " has more than ", kMaxCells, " cells");
  limits::kCellSize.check(resolution_m, "grid resolution");
  limits::kCoordinate.check(origin_m.x, "grid origin x");
  limits::kCoordinate.check(origin_m.y, "grid origin y");
  // The far corner too: every cell centre must be a plausible coordinate.
  limits::kCoordinate.check(origin_m.x + width_m(), "grid origin x + width");
  limits::kCoordinate.check(origin_m.y + height_m(), "grid origin y + height");
}

}  // namespace floorcast::core
