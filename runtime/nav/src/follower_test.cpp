#include "floorcast/nav/follower.hpp"

#include <gtest/gtest.h>

#include <numbers>

#include "floorcast/nav/detour.hpp"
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

TEST(PathFollower, ReportsBlockedWhenItMakesNoProgressWithoutStopping) {
  // The base is commanded forward but does not move (it oscillates or creeps in the real
  // case): no stop, so only the no-progress timer can report, and again each period.
  FollowerConfig c;
  PathFollower f(c, {{0, 0}, {5, 0}});
  std::vector<Event> ev;
  std::vector<double> when;
  for (int i = 0; i <= 130; ++i) {
    const std::size_t before = ev.size();
    const auto cmd = f.step({0, 0, 0}, empty_scan(), {}, core::time_at(i * 0.1), ev);
    EXPECT_GT(cmd.v_mps, 0.0);
    for (std::size_t k = before; k < ev.size(); ++k) {
      EXPECT_EQ(ev[k].kind, EventKind::Blocked);
      when.push_back(i * 0.1);
    }
  }
  ASSERT_EQ(when.size(), 2u);
  EXPECT_NEAR(when[0], c.no_progress_time_s, 0.11);
  EXPECT_NEAR(when[1], 2 * c.no_progress_time_s, 0.21);
}

TEST(PathFollower, ProgressAlongThePathKeepsTheBlockedTimerQuiet) {
  PathFollower f({}, {{0, 0}, {5, 0}});
  std::vector<Event> ev;
  for (int i = 0; i <= 130; ++i)  // 2 cm per step: slow, but on along the path
    f.step({0.02 * i, 0, 0}, empty_scan(), {}, core::time_at(i * 0.1), ev);
  EXPECT_TRUE(ev.empty());
}

TEST(PathFollower, TurnsOnTheSpotToTheGoalHeading) {
  FollowerConfig c;
  PathFollower f(c, {{0, 0}, {1, 0}}, std::numbers::pi / 2);
  core::Pose2 pose{1.0, 0.0, 0.0};  // at the goal position, facing +x
  std::vector<Event> ev;
  int turning = 0;
  for (int i = 0; i < 100 && !f.reached(); ++i) {
    const auto cmd = f.step(pose, empty_scan(), {}, core::time_at(i * 0.1), ev);
    EXPECT_EQ(cmd.v_mps, 0.0);
    if (!f.reached()) {
      EXPECT_GT(cmd.omega_radps, 0.0);  // counter-clockwise is the shorter way to +pi/2
      ++turning;
    }
    pose.theta += cmd.omega_radps * 0.1;
  }
  ASSERT_TRUE(f.reached());
  EXPECT_GT(turning, 5);
  EXPECT_LE(std::abs(core::angle_diff(std::numbers::pi / 2, pose.theta)),
            c.goal_heading_tolerance_rad + 1e-9);
  // Position-only goals stop at once.
  PathFollower g(c, {{0, 0}, {1, 0}});
  g.step({1.0, 0.0, 0.0}, empty_scan(), {}, core::time_at(0.0), ev);
  EXPECT_TRUE(g.reached());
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

TEST(RouteFollower, AReplacedLegKeepsWhatWasDrivenInItsProgress) {
  // 4 m then 4 m through a door; after 2 m of the first leg its rest is replaced by a 3 m
  // detour (2, 0) -> (2, 1.5) -> (4, 0)... whose length the route takes on.
  Route r;
  r.legs = {{0, {{0, 0}, {4, 0}}, 4.0}, {1, {{0, 0}, {4, 0}}, 4.0}};
  HandOver door;
  door.portal_id = "d";
  door.from_module = 0;
  door.to_module = 1;
  r.handovers = {door};
  r.length_m = 8.0;
  RouteFollower f({}, r);
  f.step({2.0, 0.0, 0.0}, empty_scan(), {}, core::time_at(0.0));
  EXPECT_NEAR(f.progress(), 2.0 / 8.0, 1e-9);
  const auto ahead = f.leg_path_ahead();
  ASSERT_EQ(ahead.size(), 2u);
  EXPECT_NEAR(ahead.front().x, 2.0, 1e-9);
  EXPECT_NEAR(ahead.back().x, 4.0, 1e-9);
  f.replace_leg_path({{2.0, 0.0}, {2.0, 1.5}, {4.0, 0.0}});  // 1.5 + 2.5 = 4 m
  EXPECT_NEAR(f.route().length_m, 2.0 + 4.0 + 4.0, 1e-9);
  EXPECT_NEAR(f.progress(), 2.0 / 10.0, 1e-9);
  EXPECT_EQ(f.leg(), 0u);
  EXPECT_EQ(f.route().legs[0].points.size(), 3u);
}

TEST(RouteFollower, TheRoutesGoalHeadingAppliesToTheLastLegOnly) {
  Route r;
  r.legs = {{0, {{0, 0}, {2, 0}}, 2.0}, {1, {{0, 0}, {2, 0}}, 2.0}};
  HandOver door;
  door.portal_id = "d";
  door.from_module = 0;
  door.to_module = 1;
  r.handovers = {door};
  r.length_m = 4.0;
  r.goal_heading_rad = -std::numbers::pi / 2;
  RouteFollower f({}, r);
  core::Pose2 pose;
  double heading_at_portal = 1e300;
  for (int i = 0; i < 2000 && !f.done(); ++i) {
    const std::size_t leg = f.leg();
    const auto out = f.step(pose, empty_scan(), {}, core::time_at(i * 0.1));
    if (f.leg() != leg) {
      heading_at_portal = pose.theta;
      pose = {0, 0, 0};
    }
    pose.x += out.command.v_mps * 0.1 * std::cos(pose.theta);
    pose.y += out.command.v_mps * 0.1 * std::sin(pose.theta);
    pose.theta += out.command.omega_radps * 0.1;
  }
  ASSERT_TRUE(f.done());
  EXPECT_NEAR(heading_at_portal, 0.0, 0.2);  // no turn at the door
  EXPECT_LE(std::abs(core::angle_diff(-std::numbers::pi / 2, pose.theta)), 0.1 + 1e-9);
  EXPECT_NEAR(pose.x, 2.0, 0.15);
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
  // The same with a goal heading: reached facing it.
  sc.goal_heading_rad = std::numbers::pi;
  const auto turned = simulate(fc, pl, p->points, walls, ranges, boxes, sc);
  ASSERT_TRUE(turned.reached);
  EXPECT_LE(std::abs(core::angle_diff(std::numbers::pi, turned.trajectory.back().theta)),
            fc.goal_heading_tolerance_rad + 0.16);  // the last step's turn is not recorded
}

TEST(Detour, GoesRoundABoxInsideATriangleKeepingTheInflation) {
  // A 4 x 2 m room (cells of 0.5 m, so a box covers part of a triangle only); a box of 0.3 m
  // on the straight path at (2, 1): the detour keeps the inflation from every return and
  // rejoins the path beyond it.
  const auto m = nav_testing::grid_mesh(8, 4, 0.5, {}, {0.0, 0.0});
  const MeshPlanner pl(m);
  const Box box{{2.0, 1.0}, 0.15};
  const core::Pose2 pose{1.2, 1.0, 0.0};
  io::Scan scan(720);
  std::vector<core::Vec2> returns;
  for (int i = 0; i < 720; ++i) {
    const double b = -std::numbers::pi + i * std::numbers::pi / 360;
    // Only the box reflects (the room's walls are beyond the window's interest here).
    const core::Vec2 d{std::cos(b), std::sin(b)};
    double t = 1e300;
    for (double s = 0.0; s < 3.0; s += 0.001) {
      const core::Vec2 q = pose.position() + s * d;
      if (std::abs(q.x - box.centre.x) <= box.half_m &&
          std::abs(q.y - box.centre.y) <= box.half_m) {
        t = s;
        break;
      }
    }
    scan.push(float(b), t < 1e299 ? float(t) : 0.0f);
    if (t < 1e299) returns.push_back(pose.position() + t * d);
  }
  DetourConfig dc;
  const auto d = plan_detour(pl, pose, scan, {{1.2, 1.0}, {3.8, 1.0}}, dc);
  ASSERT_TRUE(d);
  EXPECT_EQ(d->front(), pose.position());
  EXPECT_NEAR(d->back().x, 3.8, 1e-9);
  for (std::size_t i = 0; i + 1 < d->size(); ++i)
    for (double t = 0; t <= 1.0; t += 0.01) {
      const core::Vec2 q = (*d)[i] + t * ((*d)[i + 1] - (*d)[i]);
      EXPECT_GE(pl.triangle_at(q), 0) << q.x << ", " << q.y;
      for (const auto r : returns)
        ASSERT_GE(norm(q - r), dc.inflate_m - dc.cell_m) << q.x << ", " << q.y;
    }
  // Nothing in the way at all but the goal inside the box's inflation: no rejoin point.
  EXPECT_FALSE(plan_detour(pl, pose, scan, {{1.2, 1.0}, {2.0, 1.0}}, dc));
}

}  // namespace
}  // namespace floorcast::nav
