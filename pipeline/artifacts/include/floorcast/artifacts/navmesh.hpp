#pragma once
// The navigation mesh artifact (navmesh.h5), written by `map-tools polygons` (CGAL) and read by
// the runtime without CGAL: free-space polygons with holes (as drawn, and eroded by the robot
// radius), a triangulation of the eroded free space with adjacency, and the module's portals.
// Format: docs/formats.md#navmeshh5.
#include <array>
#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

#include "floorcast/core/geometry.hpp"

namespace floorcast::artifacts {

// A closed ring, last point != first point (closure implied). Outer rings counter-clockwise,
// holes clockwise.
using Ring = std::vector<core::Vec2>;

struct PolygonWithHoles {
  Ring outer;
  std::vector<Ring> holes;
  friend bool operator==(const PolygonWithHoles&, const PolygonWithHoles&) = default;
};

enum class PortalKind : std::uint8_t { Door = 0, Lift = 1 };
const char* to_string(PortalKind k);
PortalKind portal_kind_from_string(const std::string& s);  // "door" | "lift"

// A passage from this module to another: a segment in this module's map frame.
struct Portal {
  std::string id;
  PortalKind kind = PortalKind::Door;
  int target_module = -1;
  core::Vec2 a, b;
  friend bool operator==(const Portal&, const Portal&) = default;
};

// Module ids are building.yaml's (two digits in build/floors/NN); a portal's target or a file's
// module beyond this is a forged or corrupt value.
inline constexpr int kMaxModuleId = 9999;

struct NavMesh {
  int module = -1;
  double robot_radius_m = 0.0;               // erosion radius applied to `eroded`
  std::vector<PolygonWithHoles> free_space;  // as drawn
  std::vector<PolygonWithHoles> eroded;      // every point is a collision-free robot centre
  std::vector<core::Vec2> vertices;          // triangulation vertices (map frame, metres)
  std::vector<std::array<std::int32_t, 3>> triangles;  // vertex indices, counter-clockwise
  // adjacency[t][i]: the triangle across edge (v[i], v[(i+1)%3]) of triangle t, -1 if none.
  std::vector<std::array<std::int32_t, 3>> adjacency;
  std::vector<Portal> portals;

  // Throws unless there is at least one triangle, indices are in range, triangles are
  // counter-clockwise and non-degenerate, adjacency is symmetric (t's neighbour across an edge
  // has t across the same edge), and every portal leads to another module 0 .. kMaxModuleId.
  void validate() const;
  friend bool operator==(const NavMesh&, const NavMesh&) = default;
};

struct NavMeshProvenance {
  std::string source;
  std::string source_sha256;
  std::string generator;
};

struct NavMeshFile {
  NavMesh mesh;
  NavMeshProvenance provenance;
};

inline constexpr const char* kNavMeshFormat = "floorcast.navmesh";
inline constexpr int kNavMeshFormatVersion = 1;

void write_navmesh_file(const std::filesystem::path& path, const NavMesh& mesh,
                        const NavMeshProvenance& provenance);
NavMeshFile read_navmesh_file(const std::filesystem::path& path);

}  // namespace floorcast::artifacts
