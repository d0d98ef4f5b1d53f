#include "floorcast/maptools/navmesh_build.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "floorcast/core/error.hpp"

namespace floorcast::maptools {
namespace {

Polyline ring(const std::string& id, std::vector<core::Vec2> pts) {
  return {id, std::move(pts), {}, {}};
}

double segment_distance(core::Vec2 p, core::Vec2 a, core::Vec2 b) {
  const core::Vec2 ab = b - a;
  const double t = std::clamp(dot(p - a, ab) / dot(ab, ab), 0.0, 1.0);
  return norm(p - (a + t * ab));
}

// Brute force: distance from p to the nearest obstacle edge (outline and holes as drawn).
double clearance(core::Vec2 p, const std::vector<artifacts::Ring>& edges) {
  double best = 1e300;
  for (const artifacts::Ring& r : edges)
    for (std::size_t i = 0; i < r.size(); ++i)
      best = std::min(best, segment_distance(p, r[i], r[(i + 1) % r.size()]));
  return best;
}

bool in_any(const std::vector<artifacts::PolygonWithHoles>& ps, core::Vec2 p) {
  return std::any_of(ps.begin(), ps.end(), [&](const auto& q) { return contains(q, p); });
}

TEST(NavMeshBuild, ErosionClearanceMatchesBruteForce) {
  // A 6 x 4 m room with an L-shaped pillar and a wall stub; radius 0.2 m, tolerance 1 cm.
  const std::vector<Polyline> pls = {
      ring("outline", {{0, 0}, {6, 0}, {6, 4}, {0, 4}}),
      ring("pillar", {{2, 1}, {3, 1}, {3, 1.4}, {2.4, 1.4}, {2.4, 2}, {2, 2}}),
      ring("stub", {{4, 4}, {4.1, 4}, {4.1, 2.5}, {4, 2.5}}),
  };
  NavMeshOptions o;
  o.erosion_m = 0.2;
  o.fit.tolerance_m = 0.01;
  const NavMeshBuild b = build_navmesh(pls, o, "room.csv");
  EXPECT_EQ(b.outline, "polyline outline");
  ASSERT_EQ(b.mesh.free_space.size(), 1u);
  EXPECT_EQ(b.mesh.free_space[0].holes.size(), 1u);  // the stub touches the outline: no hole
  EXPECT_NO_THROW(b.mesh.validate());
  std::vector<artifacts::Ring> edges;
  for (const Polyline& p : pls) edges.push_back(p.points);
  int inside = 0;
  for (double x = 0.01; x < 6; x += 0.037)
    for (double y = 0.01; y < 4; y += 0.037) {
      const core::Vec2 p{x, y};
      const bool drawn_free = in_any(b.mesh.free_space, p);
      const double c = clearance(p, edges);
      if (in_any(b.mesh.eroded, p)) {
        ++inside;
        // Every point of the eroded region is a collision-free centre...
        ASSERT_TRUE(drawn_free) << x << "," << y;
        ASSERT_GE(c, o.erosion_m - 1e-9) << x << "," << y;
      } else if (drawn_free) {
        // ...and nothing farther than radius + tolerance from the obstacles is lost.
        ASSERT_LE(c, o.erosion_m + o.fit.tolerance_m + 1e-9) << x << "," << y;
      }
    }
  EXPECT_GT(inside, 10000);
  // The triangles tile the eroded region: equal areas.
  double tri_area = 0, poly_area = 0;
  for (const auto& t : b.mesh.triangles) {
    const core::Vec2 a = b.mesh.vertices[std::size_t(t[0])],
                     bb = b.mesh.vertices[std::size_t(t[1])],
                     c = b.mesh.vertices[std::size_t(t[2])];
    tri_area += cross(bb - a, c - a) / 2;
  }
  for (const auto& p : b.mesh.eroded) {
    poly_area += signed_area(p.outer);
    for (const artifacts::Ring& h : p.holes) poly_area += signed_area(h);  // holes are clockwise
  }
  EXPECT_NEAR(tri_area, poly_area, 1e-6 * poly_area);
}

TEST(NavMeshBuild, RoomsEnclosedByWallPolygonsAndSeeds) {
  // No outline: four walls (rectangles overlapping at the corners) enclose a 4 x 3 m room, and
  // a fifth wall outside them encloses nothing.
  const std::vector<Polyline> pls = {
      ring("s", {{0, 0}, {4.2, 0}, {4.2, 0.1}, {0, 0.1}}),
      ring("n", {{0, 3.1}, {4.2, 3.1}, {4.2, 3.2}, {0, 3.2}}),
      ring("w", {{0, 0}, {0.1, 0}, {0.1, 3.2}, {0, 3.2}}),
      ring("e", {{4.1, 0}, {4.2, 0}, {4.2, 3.2}, {4.1, 3.2}}),
      ring("far", {{10, 0}, {11, 0}, {11, 0.1}, {10, 0.1}}),
  };
  NavMeshOptions o;
  o.erosion_m = 0.2;
  const NavMeshBuild b = build_navmesh(pls, o, "walls.csv");
  EXPECT_EQ(b.outline, "enclosed by the rings");
  ASSERT_EQ(b.mesh.free_space.size(), 1u);
  EXPECT_NEAR(signed_area(b.mesh.free_space[0].outer), 4.0 * 3.0, 1e-9);
  EXPECT_NEAR(signed_area(b.mesh.eroded[0].outer), 3.6 * 2.6, 1e-9);  // axis walls: exact
  o.seeds = {{20, 20}};
  EXPECT_THROW(build_navmesh(pls, o, "walls.csv"), core::Error);
}

TEST(NavMeshBuild, AgreementWithAGridDetectsAnOffset) {
  const std::vector<Polyline> pls = {ring("o", {{0, 0}, {5, 0}, {5, 3}, {0, 3}})};
  NavMeshOptions o;
  o.erosion_m = 0.2;
  const NavMeshBuild b = build_navmesh(pls, o, "r.csv");
  // A grid whose free space is the same room, shifted right by 0.3 m.
  artifacts::OccupancyGrid grid(core::GridGeometry(70, 110, 0.05, {-0.25, -0.25}),
                                artifacts::Cell::Occupied);
  for (int r = 0; r < 70; ++r)
    for (int c = 0; c < 110; ++c) {
      const core::Vec2 p = grid.geometry().cell_center({r, c});
      if (p.x > 0.3 && p.x < 5.3 && p.y > 0 && p.y < 3) grid.set({r, c}, artifacts::Cell::Free);
    }
  const Agreement a = compare_free_space(grid, b.mesh.free_space);
  EXPECT_NEAR(a.largest_offset_m, 0.3, 0.051);
  EXPECT_NEAR(a.iou, 4.7 / 5.3, 0.02);
  const Agreement same = compare_free_space(
      grid, {artifacts::PolygonWithHoles{{{0.3, 0}, {5.3, 0}, {5.3, 3}, {0.3, 3}}, {}}});
  EXPECT_NEAR(same.iou, 1.0, 1e-9);
  EXPECT_NEAR(same.largest_offset_m, 0.0, 1e-9);
}

TEST(NavMeshBuild, ErosionLeavingNothingIsRefusedWithTheWidth) {
  // A 3 x 4 m room eroded by 1.5 m (a units slip; it crashed the triangulation): nothing left.
  const std::vector<Polyline> room = {ring("room", {{0, 0}, {3, 0}, {3, 4}, {0, 4}})};
  NavMeshOptions o;
  o.erosion_m = 1.5;
  try {
    build_navmesh(room, o, "room.csv");
    ADD_FAILURE() << "no error";
  } catch (const core::Error& e) {
    const std::string m = e.what();
    EXPECT_NE(m.find("room.csv: erosion radius 1.5 m leaves no free space"), std::string::npos)
        << m;
    EXPECT_NE(m.find("at most about 3.00 m wide"), std::string::npos) << m;
    EXPECT_NE(m.find("below 1.50 m"), std::string::npos) << m;
  }
  o.erosion_m = 1.45;
  EXPECT_GT(build_navmesh(room, o, "room.csv").mesh.triangles.size(), 0u);
  o.erosion_m = 20;  // 20 cm given as metres
  EXPECT_THROW(build_navmesh(room, o, "room.csv"), core::Error);
  const WidestPlace w =
      widest_place(build_navmesh(room, NavMeshOptions{}, "room.csv").mesh.free_space);
  EXPECT_NEAR(w.width_m, 3.0, 0.02);
  EXPECT_NEAR(w.centre_m.x, 1.5, 0.02);
}

TEST(NavMeshBuild, TooManyFittedVerticesAreRefused) {
  // A zigzag no simplification within 1 cm removes: 30 000 corners, over the 15 000 limit.
  Polyline z{"zig", {}, {}, {7}};
  const int n = 30000;
  for (int k = 0; k < n; ++k) {
    const double a = 2 * std::numbers::pi * k / n, r = 60 + (k % 2 ? 0.05 : -0.05);
    z.points.push_back({r * std::cos(a), r * std::sin(a)});
  }
  try {
    build_navmesh({z}, NavMeshOptions{}, "zig.csv");
    ADD_FAILURE() << "no error";
  } catch (const core::Error& e) {
    EXPECT_NE(std::string(e.what()).find("zig.csv: 30000 vertices after fitting"),
              std::string::npos)
        << e.what();
    EXPECT_NE(std::string(e.what()).find("at most 15000"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace floorcast::maptools
