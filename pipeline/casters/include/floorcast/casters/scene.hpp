#pragma once
// The obstacle geometry rays are cast against, exact to the source (docs/raycast.md#semantics):
// the boundary between free and blocking cells of the source grid at its own resolution, or the
// edges of the CAD free-space polygons. Both are sets of closed 2D segments in the map frame.
#include <string>
#include <vector>

#include "floorcast/artifacts/navmesh.hpp"
#include "floorcast/artifacts/occupancy_grid.hpp"
#include "floorcast/core/geometry.hpp"

namespace floorcast::casters {

// A closed segment [a, b] in the map frame (metres).
struct Segment {
  core::Vec2 a, b;
  friend bool operator==(const Segment&, const Segment&) = default;
};

// What lies beyond the grid's outer edge: a wall (the default; rays stop at the border), or
// nothing (open maps: rays that leave the grid read max range).
enum class Border { Wall, MaxRange };
const char* to_string(Border b);                  // "wall" | "max-range"
Border border_from_string(const std::string& s);  // throws naming the accepted values

// Cells that stop rays: everything not known to be free. Unknown blocks like Occupied, as in
// ROS amcl's map_calc_range (occ_state > -1 stops the ray): the robot cannot see through what
// the map does not know to be free.
inline bool blocks(artifacts::Cell c) { return c != artifacts::Cell::Free; }

// The boundary of the blocking region (plus the grid's outline when border == Wall) as maximal
// axis-aligned runs: unit cell edges separating a blocking cell from a non-blocking one, merged
// along each grid line where they are contiguous. The union of the segments is exactly the set
// of unit boundary edges (merging changes the count, never the point set), so a ray touches the
// segments first exactly where it first touches a closed blocking square.
std::vector<Segment> grid_boundary_segments(const artifacts::OccupancyGrid& grid, Border border);

// The same boundary, one segment per unit cell edge (no merging): the test oracle for the merge.
std::vector<Segment> grid_boundary_unit_edges(const artifacts::OccupancyGrid& grid, Border border);

// Every ring edge of the polygons (outer rings and holes), plus the grid outline when
// `outline` is given (border == Wall).
std::vector<Segment> polygon_segments(const std::vector<artifacts::PolygonWithHoles>& polygons,
                                      const core::GridGeometry* outline = nullptr);

// Even-odd point-in-polygon over the outer ring and holes; a point on an edge counts as inside.
bool inside(const artifacts::PolygonWithHoles& polygon, core::Vec2 p);
bool inside_any(const std::vector<artifacts::PolygonWithHoles>& polygons, core::Vec2 p);

// The table lattice for a requested resolution (docs/raycast.md#resolution). The table cell
// size must be m times the source cell size with m a positive ODD integer (m = 1: the grid's own
// resolution). Odd, because then every table cell centre is a source cell centre: it lies inside
// exactly one source cell (whose state decides whether the cell is cast) and at least half a
// source cell away from every boundary. With even m the centres sit exactly on source cell
// corners, touching four source cells, and "the cell whose centre is in an obstacle" has no
// single answer. A finer table than the source (m < 1), a non-integer or even ratio, are refused.
// The table has ceil(rows / m) x ceil(cols / m) cells from the same origin, so it covers the whole
// grid; cells whose centre falls outside the grid are never cast.
struct TableLattice {
  core::GridGeometry geometry;  // the table's cells
  int factor = 1;               // m: table cell size / source cell size
  // The source cell holding table cell t's centre (may be outside the source grid).
  core::CellIndex source_cell(core::CellIndex t) const {
    return {t.row * factor + factor / 2, t.col * factor + factor / 2};
  }
};
TableLattice table_lattice(const core::GridGeometry& source, double resolution_m);

}  // namespace floorcast::casters
