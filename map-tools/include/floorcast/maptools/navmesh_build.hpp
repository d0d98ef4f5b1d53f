#pragma once
// Polyline CSV -> navigation mesh (navmesh.h5): rings fitted and repaired (rings.hpp), free space
// as polygons with holes (CGAL, exact), eroded by the robot radius with rounded corners, and
// triangulated (constrained Delaunay, marked domain) with adjacency, plus the module's portals.
#include <optional>
#include <string>
#include <vector>

#include "floorcast/artifacts/navmesh.hpp"
#include "floorcast/artifacts/occupancy_grid.hpp"
#include "floorcast/maptools/rings.hpp"

namespace floorcast::maptools {

struct NavMeshOptions {
  FitOptions fit;
  double erosion_m = 0.2;  // robot radius + clearance
  std::optional<artifacts::Ring>
      boundary;                   // the building outline (map frame); else see build_navmesh
  std::vector<core::Vec2> seeds;  // if given, keep only the free regions holding a seed
  // Rooms or zones (closed polylines, e.g. a DXF's zone layer): if given, the free space is
  // their union minus the obstacles, and no outline is looked for.
  std::vector<Polyline> regions;
  int module = -1;
  std::vector<artifacts::Portal> portals;
};

struct NavMeshBuild {
  artifacts::NavMesh mesh;
  std::size_t ring_count = 0;
  std::string outline;  // "boundary", "polyline <id>" or "enclosed by the rings"
};

// The outline is the boundary if given; else the largest ring if it encloses the centroids of all
// the others; else the free space is what the rings enclose (the holes of their union, e.g.
// rooms between wall polygons). Every other ring is an obstacle. Throws naming the source file
// and polyline for rings that cannot be repaired, and for a seed lying in no free region.
NavMeshBuild build_navmesh(const std::vector<Polyline>& polylines, const NavMeshOptions& options,
                           const std::string& source);

// The widest place of some free space: the centre and diameter of (about) its largest
// inscribed disc, i.e. how wide the roomiest part is; an erosion radius of half the width or
// more leaves nothing. Width 0 for no free space.
struct WidestPlace {
  core::Vec2 centre_m;
  double width_m = 0;
};
WidestPlace widest_place(const std::vector<artifacts::PolygonWithHoles>& free);

bool contains(const artifacts::PolygonWithHoles& p,
              core::Vec2 q);  // inside the outer ring and no hole

// How well a grid's free space and polygons agree, on the grid's cells (a cell is "in" the
// polygons when its centre is): IoU of the free sets, and the largest offset, the symmetric
// Hausdorff distance between the two free-space boundaries.
struct Agreement {
  double iou = 0;
  double largest_offset_m = 0;
  std::size_t grid_free = 0, polygon_free = 0, both = 0;
};
Agreement compare_free_space(const artifacts::OccupancyGrid& grid,
                             const std::vector<artifacts::PolygonWithHoles>& free);

// navmesh.png: the grid (if given) underneath, the drawn free space outlined blue, the eroded
// space filled light green, the triangles in dark green, the portals red. PNG bytes.
std::string render_navmesh_preview(const artifacts::NavMesh& mesh,
                                   const artifacts::OccupancyGrid* grid);

}  // namespace floorcast::maptools
