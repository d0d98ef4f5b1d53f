#pragma once
// Internal seam to the two CGAL translation units (CGAL compiles slowly: it lives in exactly
// these two files, and nothing else includes CGAL).
#include <array>
#include <cstdint>
#include <optional>
#include <vector>

#include "floorcast/artifacts/navmesh.hpp"

namespace floorcast::maptools::cgal {

struct FreeSpace {
  std::vector<artifacts::PolygonWithHoles> drawn;  // outer minus the union of the obstacles
  std::vector<artifacts::PolygonWithHoles>
      eroded;  // points at least `radius` from every obstacle and the outline
};

// Exact Boolean operations (CGAL Polygon_set_2 over Epeck). With an outline, the drawn free
// space is the outline minus the union of the obstacles; without one, it is what the obstacles
// enclose: the holes of their union, minus the union. Erosion by a disc of `radius_m`
// with rounded corners: the complement is dilated (Minkowski sum, CGAL reduced convolution)
// with a regular polygon circumscribing the disc, so every point kept is truly >= radius
// away; the polygon's sides stay within `tolerance_m` of the circle. Rings must be simple.
// With `regions` (rooms of a zone layer), the drawn free space is their union minus the
// obstacles, and the outline is not used.
FreeSpace build_free_space(const std::optional<artifacts::Ring>& outline,
                           const std::vector<artifacts::Ring>& obstacles, double radius_m,
                           double tolerance_m, const std::vector<artifacts::Ring>& regions = {});

// The number of sides of a regular polygon circumscribing a circle of `radius_m` whose
// vertices lie at most `tolerance_m` outside it (at least 8).
int disc_sides(double radius_m, double tolerance_m);

struct Triangulation {
  std::vector<core::Vec2> vertices;
  std::vector<std::array<std::int32_t, 3>> triangles;  // counter-clockwise
  std::vector<std::array<std::int32_t, 3>> adjacency;  // across edge (v[i], v[i+1]), -1 if none
};

// Constrained Delaunay triangulation of the polygons (CGAL CDT, Epick with exact predicates),
// keeping the faces of the marked domain: odd nesting depth counted from the infinite face
// (CGAL manual, 2D Triangulations, "Triangulating a Polygonal Domain").
Triangulation triangulate(const std::vector<artifacts::PolygonWithHoles>& polygons);

}  // namespace floorcast::maptools::cgal
