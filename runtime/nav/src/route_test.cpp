#include "floorcast/nav/route.hpp"

#include <gtest/gtest.h>

#include "floorcast/core/error.hpp"
#include "floorcast/nav_testing/fixtures.hpp"

namespace floorcast::nav {
namespace {

using nav_testing::grid_mesh;

// Three 10 x 6 m modules: 0 and 1 side by side on floor 0 (door at x = 10 / x = 0, y in
// [2, 3]), 2 above 1 on floor 1 (a lift at (5, 6) in both), and module 1 split by a wall at
// x in [6, 7) so that its right part is reached only through module 2.
struct Campus {
  manifest::Building b;
  std::map<int, std::shared_ptr<const MeshPlanner>> planners;
};

Campus small_campus() {
  Campus c;
  for (int id = 0; id < 3; ++id) {
    manifest::ModuleSpec m;
    m.id = id;
    m.floor = id == 2 ? 1 : 0;
    m.building_offset_m = id == 0 ? core::Vec2{0, 0} : core::Vec2{10, 0};
    c.b.modules.push_back(m);
  }
  // Meshes end 0.2 m short of the outline, as the eroded campus meshes do.
  c.planners[0] = std::make_shared<const MeshPlanner>(grid_mesh(24, 14, 0.4, {}, {0.2, 0.2}, 1, 0));
  c.planners[1] = std::make_shared<const MeshPlanner>(
      grid_mesh(24, 14, 0.4, {{15, 0, 16, 13}}, {0.2, 0.2}, 2, 1));
  c.planners[2] = std::make_shared<const MeshPlanner>(grid_mesh(24, 14, 0.4, {}, {0.2, 0.2}, 3, 2));
  c.b.portals.push_back(
      {"d0-1", artifacts::PortalKind::Door, {0, {10, 2}, {10, 3}}, {1, {0, 2}, {0, 3}}});
  c.b.portals.push_back({"l1-2",
                         artifacts::PortalKind::Lift,
                         {1, {4.5, 5.8}, {5.5, 5.8}},
                         {2, {4.5, 5.8}, {5.5, 5.8}}});
  c.b.portals.push_back({"l1b-2",
                         artifacts::PortalKind::Lift,
                         {1, {8.5, 5.8}, {9.5, 5.8}},
                         {2, {8.5, 5.8}, {9.5, 5.8}}});
  return c;
}

TEST(RouteGraph, InOneModuleIsTheMeshPath) {
  auto c = small_campus();
  const RouteGraph g(c.b, c.planners);
  const auto r = g.plan({0, {1, 1}}, {0, {8, 5}});
  ASSERT_EQ(r.legs.size(), 1u);
  EXPECT_TRUE(r.handovers.empty());
  EXPECT_NEAR(r.length_m, std::hypot(7.0, 4.0), 1e-9);
}

TEST(RouteGraph, ThroughADoorWithTheHandOverInBothFrames) {
  auto c = small_campus();
  const RouteGraph g(c.b, c.planners);
  const auto r = g.plan({0, {1, 2.5}}, {1, {3, 2.5}});
  ASSERT_EQ(r.legs.size(), 2u);
  ASSERT_EQ(r.handovers.size(), 1u);
  const auto& h = r.handovers[0];
  EXPECT_EQ(h.portal_id, "d0-1");
  EXPECT_EQ(h.from_module, 0);
  EXPECT_EQ(h.to_module, 1);
  EXPECT_NEAR(h.in_from.x, 10.0, 1e-12);
  EXPECT_NEAR(h.in_to.x, 0.0, 1e-12);
  EXPECT_NEAR(h.in_from.y, 2.5, 1e-12);
  EXPECT_NEAR(h.in_from.theta, 0.0, 1e-9);  // facing +x, out of module 0
  EXPECT_NEAR(h.in_to.theta, 0.0, 1e-9);
  // The hand-over pose is the same place in the building frame.
  const core::Vec2 b0 = core::Vec2{h.in_from.x, h.in_from.y} + core::Vec2{0, 0};
  const core::Vec2 b1 = core::Vec2{h.in_to.x, h.in_to.y} + core::Vec2{10, 0};
  EXPECT_NEAR(norm(b0 - b1), 0.0, 1e-12);
  EXPECT_EQ(r.legs[0].points.back(), (core::Vec2{10, 2.5}));
  EXPECT_EQ(r.legs[1].points.front(), (core::Vec2{0, 2.5}));
  EXPECT_NEAR(r.length_m, 9.0 + 3.0, 1e-9);  // straight along y = 2.5
  EXPECT_EQ(r.modules(), (std::vector<int>{0, 1}));
}

TEST(RouteGraph, AroundAWallByTwoLifts) {
  auto c = small_campus();
  const RouteGraph g(c.b, c.planners);
  const auto r = g.plan({0, {1, 2.5}}, {1, {8, 2}});
  EXPECT_EQ(r.modules(), (std::vector<int>{0, 1, 2, 1}));
  ASSERT_EQ(r.handovers.size(), 3u);
  EXPECT_EQ(r.handovers[1].kind, artifacts::PortalKind::Lift);
  EXPECT_EQ(r.handovers[1].to_floor, 1);
  EXPECT_EQ(r.handovers[2].portal_id, "l1b-2");
  EXPECT_EQ(r.handovers[2].to_floor, 0);
  // Two lift rides: 2 x (wait + one floor) plus the driving.
  const RouteOptions o;
  EXPECT_NEAR(r.cost_s,
              r.length_m / o.nominal_speed_mps + 2 * (o.lift_wait_s + o.lift_ride_s_per_floor),
              1e-6);
  for (const auto& l : r.legs)
    for (std::size_t i = 0; i + 1 < l.points.size(); ++i)
      EXPECT_FALSE(l.module == 1 && l.points[i].x < 6 && l.points[i + 1].x > 7)
          << "through the wall";
}

TEST(RouteGraph, RefusesWithAReason) {
  auto c = small_campus();
  {
    const RouteGraph g(c.b, c.planners);
    EXPECT_THROW(g.plan({7, {1, 1}}, {0, {2, 2}}), core::Error);
    try {
      g.plan({0, {1, 1}}, {0, {30, 2}});
      FAIL();
    } catch (const core::Error& e) {
      EXPECT_NE(std::string(e.what()).find("goal (30, 2) in module 0 is not reachable"),
                std::string::npos)
          << e.what();
    }
  }
  c.b.portals.pop_back();  // no way back down to module 1's right part
  const RouteGraph g(c.b, c.planners);
  try {
    g.plan({0, {1, 1}}, {1, {8, 2}});
    FAIL();
  } catch (const core::Error& e) {
    EXPECT_NE(std::string(e.what()).find("no route from module 0 to module 1: no portal path"),
              std::string::npos)
        << e.what();
  }
}

TEST(RouteGraph, ModuleZeroToFourteenOnTheCampus) {
  const auto dir = nav_testing::campus_floors(FLOORCAST_FLOORS_DIR);
  if (!dir) GTEST_SKIP() << "no campus artifacts in " << FLOORCAST_FLOORS_DIR << " (make floors)";
  const auto b = manifest::load_building(FLOORCAST_BUILDING);
  const auto g = RouteGraph::load(*dir, b);
  EXPECT_TRUE(g.unusable_portals().empty());
  const auto r = g.plan({0, {20.01, 10.01}}, {14, {17.51, 10.01}});
  EXPECT_EQ(r.modules(), (std::vector<int>{0, 1, 2, 7, 12, 13, 14}));
  for (const auto& l : r.legs) {
    const auto& m = g.planner(l.module).mesh();
    const auto edges = nav_testing::polygon_edges(m.eroded);
    // Inner segments (not the steps onto a portal midpoint) stay in the eroded free space.
    for (std::size_t i = 1; i + 2 < l.points.size(); ++i)
      EXPECT_TRUE(
          nav_testing::segment_in_free_space(l.points[i], l.points[i + 1], m.eroded, edges, 1e-6))
          << "module " << l.module << " segment " << i;
  }
}

}  // namespace
}  // namespace floorcast::nav
