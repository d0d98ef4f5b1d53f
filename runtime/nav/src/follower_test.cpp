#include "floorcast/nav/follower.hpp"

#include <gtest/gtest.h>

#include <numbers>

#include "floorcast/nav/sim.hpp"
#include "floorcast/nav_testing/fixtures.hpp"

namespace floorcast::nav {
namespace {

io::Scan empty_scan() {
  io::Scan s(360);
  for (int i = 0; i < 360; ++i) s.push(float(-std::numbers::pi + i * std::numbers::pi / 180), 0.0f);
  return s;
}

// A wall across the robot's way, `d` metres ahead (robot frame), as a 360-beam scan.
io::Scan wall_ahead(double d) {
  io::Scan s(360);
  for (int i = 0; i < 360; ++i) {
    const double b = -std::numbers::pi + i * std::numbers::pi / 180;
    s.push(float(b), std::cos(b) > 0.05 ? float(d / std::cos(b)) : 0.0f);
  }
  return s;
}

TEST(PathFollower, AcceleratesWithinTheLimitsAlongAStraightPath) {
  FollowerConfig c;
  PathFollower f(c, {{0, 0}, {5, 0}});
  std::vector<Event> ev;
  double last_v = 0;
  for (int i = 0; i < 20; ++i) {
    const auto cmd = f.step({0.0, 0.0, 0.0}, empty_scan(), {}, core::time_at(i * 0.1), ev);
    EXPECT_LE(cmd.v_mps - last_v, c.max_accel_mps2 * 0.1 + 1e-12);
    EXPECT_LE(cmd.v_mps, c.max_v_mps + 1e-12);
    EXPECT_NEAR(cmd.omega_radps, 0.0, 1e-9);
    last_v = cmd.v_mps;
  }
  EXPECT_NEAR(last_v, c.max_v_mps, 1e-9);
  EXPECT_TRUE(ev.empty());
}

TEST(PathFollower, RotatesInPlaceWhenFacingAway) {
  PathFollower f({}, {{0, 0}, {5, 0}});
  std::vector<Event> ev;
  io::DriveCommand cmd;
  for (int i = 0; i < 10; ++i)
    cmd = f.step({0, 0, 3.0}, empty_scan(), {}, core::time_at(i * 0.1), ev);
  EXPECT_EQ(cmd.v_mps, 0.0);
  EXPECT_LT(cmd.omega_radps, -0.5);  // the shorter way round from 3 rad to 0 is clockwise
}

TEST(PathFollower, StopsInsideTheFootprintMarginThenReportsBlocked) {
  FollowerConfig c;
  PathFollower f(c, {{0, 0}, {5, 0}});
  std::vector<Event> ev;
  io::DriveCommand cmd;
  for (int i = 0; i < 10; ++i)
    cmd = f.step({0, 0, 0}, empty_scan(), {}, core::time_at(i * 0.1), ev);
  ASSERT_GT(cmd.v_mps, 0.0);
  cmd = f.step({0, 0, 0}, wall_ahead(0.2), {}, core::time_at(1.0), ev);
  EXPECT_EQ(cmd.v_mps, 0.0);  // braking is not rate-limited
  ASSERT_EQ(ev.size(), 1u);
  EXPECT_EQ(ev[0].kind, EventKind::ObstacleStop);
  for (int i = 1; i <= 35; ++i)
    f.step({0, 0, 0}, wall_ahead(0.2), {}, core::time_at(1.0 + i * 0.1), ev);
  ASSERT_EQ(ev.size(), 2u);
  EXPECT_EQ(ev[1].kind, EventKind::Blocked);
  EXPECT_NEAR(ev[1].where.x, 0.2, 1e-6);
}

TEST(PathFollower, BacksOffAndTurnsAwayFromTheBumpedSide) {
  FollowerConfig c;
  PathFollower f(c, {{0, 0}, {5, 0}});
  std::vector<Event> ev;
  io::Hazards left;
  left.bump_left = true;
  auto cmd = f.step({0, 0, 0}, empty_scan(), left, core::time_at(0.0), ev);
  ASSERT_EQ(ev.size(), 1u);
  EXPECT_EQ(ev[0].kind, EventKind::Bump);
  EXPECT_LT(cmd.v_mps, 0.0);
  cmd = f.step({0, 0, 0}, empty_scan(), {}, core::time_at(0.5), ev);
  EXPECT_LT(cmd.v_mps, 0.0);
  for (int i = 0; i < 5; ++i)
    cmd = f.step({0, 0, 0}, empty_scan(), {}, core::time_at(1.1 + 0.1 * i), ev);
  EXPECT_EQ(cmd.v_mps, 0.0);
  EXPECT_LT(cmd.omega_radps, 0.0);  // bumped on the left: turn right
}

TEST(PathFollower, SteersThroughTheFreeValleyAroundAnObstacle) {
  // A post 0.27 m ahead, inside the look-ahead on the path's line: VFH+ steers to one side of it.
  PathFollower f({}, {{0, 0}, {5, 0}});
  io::Scan s(360);
  for (int i = 0; i < 360; ++i) {
    const double b = -std::numbers::pi + i * std::numbers::pi / 180;
    s.push(float(b), std::abs(b) < 0.1 ? 0.27f : 0.0f);
  }
  std::vector<Event> ev;
  io::DriveCommand cmd;
  for (int i = 0; i < 10; ++i) cmd = f.step({0, 0, 0}, s, {}, core::time_at(i * 0.1), ev);
  EXPECT_GT(std::abs(cmd.omega_radps), 0.2);
}

// The route follower's events, driven by a perfect kinematic loop.
TEST(RouteFollower, ProgressPortalAndLiftEvents) {
  Route r;
  r.legs = {{0, {{0, 0}, {4, 0}}, 4.0}, {1, {{0, 0}, {2, 0}}, 2.0}, {2, {{0, 0}, {2, 0}}, 2.0}};
  HandOver door, lift;
  door.portal_id = "d";
  door.from_module = 0;
  door.to_module = 1;
  lift.portal_id = "l";
  lift.kind = artifacts::PortalKind::Lift;
  lift.from_module = 1;
  lift.to_module = 2;
  r.handovers = {door, lift};
  r.length_m = 8.0;
  RouteFollower f({}, r);
  core::Pose2 pose;
  std::vector<Event> all;
  for (int i = 0; i < 2000 && !f.done(); ++i) {
    if (f.waiting_for_lift()) {
      pose = {0, 0, 0};
      f.lift_arrived();
    }
    const std::size_t leg = f.leg();
    const auto out = f.step(pose, empty_scan(), {}, core::time_at(i * 0.1));
    all.insert(all.end(), out.events.begin(), out.events.end());
    if (f.leg() != leg) pose = {0, 0, 0};  // through the door: the next module's frame
    const double v = out.command.v_mps, w = out.command.omega_radps;
    pose.x += v * 0.1 * std::cos(pose.theta);
    pose.y += v * 0.1 * std::sin(pose.theta);
    pose.theta += w * 0.1;
  }
  ASSERT_TRUE(f.done());
  std::vector<std::string> seen;
  for (const auto& e : all)
    seen.push_back(std::string(to_string(e.kind)) +
                   (e.kind == EventKind::Progress ? std::to_string(e.percent) : e.portal_id));
  const std::vector<std::string> expect{"progress25", "portald",     "progress50",  "liftl",
                                        "progress75", "progress100", "goal_reached"};
  EXPECT_EQ(seen, expect);
}

TEST(Simulation, DrivesAroundABoxOnThePathWithoutTouchingIt) {
  const auto m = nav_testing::grid_mesh(20, 10, 0.5, {{8, 0, 9, 5}}, {0.2, 0.2});
  const MeshPlanner pl(m);
  const auto p = pl.path(pl.locate({1.0, 1.0}), pl.locate({9.0, 1.0}));
  ASSERT_TRUE(p);
  // The drawn walls: the mesh is eroded by 0.2 m, so the room's walls lie 0.2 m outside it.
  std::vector<std::pair<core::Vec2, core::Vec2>> walls{
      {{0, 0}, {10.4, 0}},    {{10.4, 0}, {10.4, 5.4}}, {{10.4, 5.4}, {0, 5.4}}, {{0, 5.4}, {0, 0}},
      {{4.0, 0}, {4.0, 3.2}}, {{4.0, 3.2}, {5.4, 3.2}}, {{5.4, 3.2}, {5.4, 0}}};
  const auto ranges = segment_ranges(walls, 12.0);
  SimConfig sc;
  FollowerConfig fc;
  const auto clear = simulate(fc, pl, p->points, walls, ranges, {}, sc);
  EXPECT_TRUE(clear.reached);
  EXPECT_GE(clear.min_wall_clearance_m, fc.robot_radius_m);
  // A box on the first leg of the path.
  const core::Vec2 a = p->points[0], b = p->points[1];
  const std::vector<Box> boxes{{a + 0.5 * (b - a), 0.15}};
  const auto boxed = simulate(fc, pl, p->points, walls, ranges, boxes, sc);
  EXPECT_TRUE(boxed.reached);
  EXPECT_EQ(boxed.bumps, 0);
  EXPECT_FALSE(boxed.box_collision);
  EXPECT_GE(boxed.min_wall_clearance_m, fc.robot_radius_m);
}

}  // namespace
}  // namespace floorcast::nav
