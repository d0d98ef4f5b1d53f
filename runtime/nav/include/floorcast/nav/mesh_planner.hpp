#pragma once
// Paths inside one module on its navigation mesh (navmesh.h5): point location with projection
// onto the nearest reachable point, A* over the triangle adjacency graph, and the funnel
// algorithm (string pulling) through the triangle corridor A* found. The mesh triangulates the
// free space eroded by robot radius + clearance, so every point of a path is a collision-free
// robot centre and the path bends only at corners of the eroded polygons. docs/navigation.md.
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "floorcast/artifacts/navmesh.hpp"
#include "floorcast/core/geometry.hpp"

namespace floorcast::nav {

// Where a query point lands on the mesh: the triangle holding `point`, which is the query
// itself when it lies on the mesh, else its projection onto the nearest mesh boundary edge.
struct MeshLocation {
  int triangle = -1;
  core::Vec2 point;
  double distance_m = 0.0;  // |query - point|; 0 on the mesh
};

struct MeshPath {
  std::vector<core::Vec2> points;  // start, the corners it bends around, goal
  double length_m = 0.0;
};

// Triangles A* must not enter (a temporary obstacle); indexed by triangle, empty = none.
using TriangleMask = std::vector<std::uint8_t>;

class MeshPlanner {
 public:
  // Validates the mesh (artifacts::NavMesh::validate) and indexes its triangles for point location.
  explicit MeshPlanner(artifacts::NavMesh mesh);

  const artifacts::NavMesh& mesh() const { return mesh_; }
  int module() const { return mesh_.module; }

  // The triangle containing p (on an edge: one of the two), or -1.
  int triangle_at(core::Vec2 p) const;
  // p on the mesh, or its projection onto the nearest boundary edge. Throws on an empty mesh.
  MeshLocation locate(core::Vec2 p) const;
  // locate(), refused when the projection is farther than tolerance_m: the message names
  // `what` (e.g. "goal"), the module, the point, the nearest reachable point and its distance.
  MeshLocation locate_within(core::Vec2 p, double tolerance_m, const std::string& what) const;

  // The shortest path through the corridor A* finds between two located points; nullopt when
  // no corridor joins them (separate regions, or every corridor crosses a blocked triangle).
  std::optional<MeshPath> path(const MeshLocation& from, const MeshLocation& to,
                               const TriangleMask& blocked = {}) const;

  // Connected region of each triangle (regions numbered 0..region_count()-1).
  int region_of(int triangle) const { return region_[std::size_t(triangle)]; }
  int region_count() const { return region_count_; }

 private:
  std::optional<std::vector<int>> corridor(const MeshLocation& from, const MeshLocation& to,
                                           const TriangleMask& blocked) const;
  bool line_of_sight(int from_triangle, core::Vec2 p, core::Vec2 q,
                     const TriangleMask& blocked) const;
  void shortcut(MeshPath& path, int from_triangle, const TriangleMask& blocked) const;
  MeshPath funnel(const std::vector<int>& corridor, core::Vec2 from, core::Vec2 to) const;

  artifacts::NavMesh mesh_;
  // Uniform bucket grid over the mesh's bounding box; bucket b lists the triangles whose
  // bounding boxes overlap it (bucket_start_[b] .. bucket_start_[b+1]).
  core::Vec2 lo_, hi_;
  double bucket_m_ = 1.0;
  int bucket_cols_ = 1, bucket_rows_ = 1;
  std::vector<std::int32_t> bucket_start_, bucket_items_;
  // Boundary edges (triangle, edge index), for projection of off-mesh points.
  std::vector<std::pair<std::int32_t, std::int32_t>> boundary_;
  std::vector<int> region_;
  int region_count_ = 0;
};

// Shortest distance from p to segment ab and the closest point.
core::Vec2 closest_on_segment(core::Vec2 p, core::Vec2 a, core::Vec2 b);
double path_length(const std::vector<core::Vec2>& points);

}  // namespace floorcast::nav
