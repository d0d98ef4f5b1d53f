#include "floorcast/artifacts/navmesh.hpp"

#include <gtest/gtest.h>

#include "floorcast/artifacts/info.hpp"
#include "floorcast/core/error.hpp"
#include "floorcast/testing/testing.hpp"

namespace floorcast::artifacts {
namespace {

// A 2 x 1 rectangle split into two counter-clockwise triangles sharing the diagonal (1, 3).
NavMesh sample_mesh() {
  NavMesh m;
  m.module = 4;
  m.robot_radius_m = 0.2;
  m.free_space = {{{{0, 0}, {2, 0}, {2, 1}, {0, 1}}, {{{0.5, 0.4}, {0.5, 0.6}, {0.7, 0.6}}}}};
  m.eroded = {{{{0.2, 0.2}, {1.8, 0.2}, {1.8, 0.8}, {0.2, 0.8}}, {}}};
  m.vertices = {{0.2, 0.2}, {1.8, 0.2}, {1.8, 0.8}, {0.2, 0.8}};
  m.triangles = {{0, 1, 3}, {1, 2, 3}};
  m.adjacency = {{-1, 1, -1}, {-1, -1, 0}};
  m.portals = {{"d04-05", PortalKind::Door, 5, {2, 0.2}, {2, 0.8}},
               {"lift-a", PortalKind::Lift, 9, {0.2, 0.2}, {0.4, 0.4}}};
  return m;
}

TEST(NavMeshFile, RoundTrip) {
  testing::TempDir dir;
  const NavMesh m = sample_mesh();
  write_navmesh_file(dir / "navmesh.h5", m, {"walls.csv", "abc", "test"});
  const NavMeshFile back = read_navmesh_file(dir / "navmesh.h5");
  EXPECT_EQ(back.mesh, m);
  EXPECT_EQ(back.provenance.source, "walls.csv");
  EXPECT_NE(describe_artifact(dir / "navmesh.h5").find("d04-05: door to module 5"),
            std::string::npos);
}

TEST(NavMeshFile, EmptyMeshIsRefused) {
  // Nothing to plan on is not a mesh (issue 16: it was reported as validated).
  testing::TempDir dir;
  NavMesh m;
  EXPECT_THROW(write_navmesh_file(dir / "navmesh.h5", m, {}), core::Error);
  EXPECT_EQ(testing::count_files(dir.path()), 0);
}

TEST(NavMesh, ValidateCatchesBrokenTopology) {
  NavMesh m = sample_mesh();
  m.adjacency[1][2] = -1;  // not symmetric
  EXPECT_THROW(m.validate(), core::Error);
  m = sample_mesh();
  m.triangles[0] = {0, 3, 1};  // clockwise
  EXPECT_THROW(m.validate(), core::Error);
  m = sample_mesh();
  m.triangles[0][0] = 17;
  EXPECT_THROW(m.validate(), core::Error);
  testing::TempDir dir;
  EXPECT_THROW(write_navmesh_file(dir / "bad.h5", m, {}), core::Error);
  EXPECT_EQ(testing::count_files(dir.path()), 0);
}

}  // namespace
}  // namespace floorcast::artifacts
