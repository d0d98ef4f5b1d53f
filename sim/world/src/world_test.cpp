// The world's physics, doors, lifts, people and kidnap against closed forms and the fixture.
#include "floorcast/sim_world/world.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "fixture.hpp"
#include "floorcast/core/error.hpp"

namespace floorcast::sim_world {
namespace {

constexpr double kPi = std::numbers::pi;

WorldOptions exact() {
  WorldOptions o;
  o.slip_sigma = 0;
  o.encoder_noise_m = 0;
  return o;
}

struct Rig {
  testing::FixtureBuilding fx;
  BuildingMap map;
  World world;
  core::TimePoint t{};
  Rig(const std::string& name, ModulePose start, WorldOptions o = exact())
      : fx(name), map(BuildingMap::load(fx.floors, fx.building)), world(map, o, start) {}
  // Drives for `s` seconds of 5 ms steps.
  void drive(double left, double right, double s) {
    for (long i = 0, n = std::lround(s / 0.005); i < n; ++i) {
      t += std::chrono::milliseconds(5);
      world.step(t, left, right);
    }
  }
  std::vector<WorldEvent> events_of(const std::string& kind) {
    std::vector<WorldEvent> out;
    for (auto& e : world.take_events())
      if (e.kind == kind) out.push_back(e);
    return out;
  }
};

TEST(WorldPhysics, AStraightLineAndAnArcMatchTheClosedForm) {
  Rig r("closed_form", {0, {1.0, 2.0, 0.0}});
  r.drive(0.2, 0.2, 2.0);
  auto p = r.world.robot();
  EXPECT_NEAR(p.pose.x, 1.4, 1e-9);
  EXPECT_NEAR(p.pose.y, 2.0, 1e-9);
  EXPECT_NEAR(r.world.encoder_travel_m().first, 0.4, 1e-9);

  // v = 0.15 m/s, omega = 0.1 / 0.235 rad/s from (1.4, 2.0, 0): the circle of radius v / omega.
  r.drive(0.1, 0.2, 3.0);
  const double v = 0.15, w = 0.1 / 0.235, T = 3.0;
  p = r.world.robot();
  EXPECT_NEAR(p.pose.x, 1.4 + v / w * std::sin(w * T), 1e-9);
  EXPECT_NEAR(p.pose.y, 2.0 + v / w * (1 - std::cos(w * T)), 1e-9);
  EXPECT_NEAR(p.pose.theta, w * T, 1e-9);
  EXPECT_NEAR(r.world.encoder_travel_m().second, 0.4 + 0.6, 1e-9);
}

TEST(WorldPhysics, SlipMakesTheEncodersDifferFromTheMotionByAboutSigma) {
  double sum = 0, sum2 = 0;
  constexpr int kRuns = 40;
  for (int seed = 1; seed <= kRuns; ++seed) {
    WorldOptions o;  // sigma 1 %, encoder noise 1 mm per sqrt(m)
    o.seed = std::uint64_t(seed);
    Rig r("slip", {0, {1.0, 2.0, 0.0}}, o);
    r.drive(0.25, 0.25, 4.0);  // 1 m by the encoders
    const auto [el, er] = r.world.encoder_travel_m();
    EXPECT_NEAR(el, 1.0, 0.01);
    const auto p = r.world.robot().pose;
    const double travelled = std::hypot(p.x - 1.0, p.y - 2.0);
    const auto [sl, sr] = r.world.slip();
    EXPECT_NEAR(travelled, 0.5 * (sl + sr) * 1.0, 2e-3);  // the ground's travel, not the counts
    const double rel = travelled / (0.5 * (el + er)) - 1.0;
    sum += rel;
    sum2 += rel * rel;
  }
  const double mean = sum / kRuns, sd = std::sqrt(sum2 / kRuns - mean * mean);
  // Both wheels' scales average: sigma / sqrt(2) = 0.71 %.
  EXPECT_GT(sd, 0.004);
  EXPECT_LT(sd, 0.011);
  EXPECT_LT(std::abs(mean), 0.004);
}

TEST(WorldPhysics, AWallStopsTheRobotPressesTheBumperAndNothingTunnels) {
  Rig r("wall", {0, {5.0, 1.0, 0.0}});
  r.drive(0.5, 0.5, 1.2);  // 0.5 m/s into the wall at x = 5.70, 0.53 m of travel free
  const auto p = r.world.robot();
  EXPECT_EQ(p.module, 0);
  EXPECT_NEAR(p.pose.x, 5.70 - 0.17, 2e-4);
  EXPECT_LE(p.pose.x, 5.70 - 0.17);
  EXPECT_EQ(r.world.bumps(), (std::pair{true, true}));  // head on: both halves
  const auto bumps = r.events_of("bump");
  ASSERT_EQ(bumps.size(), 1u);
  EXPECT_EQ(bumps[0].detail.substr(0, 2), "0 ");
  EXPECT_NEAR(core::to_seconds(bumps[0].t), 0.53 / 0.5, 0.01);
  r.drive(0.5, 0.5, 2.0);  // keeps pushing: one contact, still no tunnel
  EXPECT_EQ(r.world.bumps(), (std::pair{true, true}));
  EXPECT_LE(r.world.robot().pose.x, 5.70 - 0.17);
  EXPECT_TRUE(r.events_of("bump").empty());
  r.drive(0, 0, 0.1);
  EXPECT_EQ(r.world.bumps(), (std::pair{false, false}));  // released once it stops pushing
  // Turned 60 degrees to the left of the wall's normal the contact is on the right bumper.
  r.drive(-0.2, 0.2, (kPi / 3) * 0.235 / 0.4);
  r.drive(-0.2, -0.2, 0.5);
  r.drive(0.3, 0.3, 3.0);
  EXPECT_EQ(r.world.bumps(), (std::pair{false, true}));
  EXPECT_GE(r.world.clearance(0, r.world.robot().pose.position(), 1.0), 0.17 - 1e-9);
}

TEST(WorldDoors, CrossingTheDoorMovesTheRobotIntoTheNextModulesFrame) {
  Rig r("door", {0, {5.0, 2.0, 0.0}});
  r.drive(0.3, 0.3, 5.0);  // 1.5 m: through the doorway at x = 6.01
  const auto p = r.world.robot();
  EXPECT_EQ(p.module, 1);
  EXPECT_NEAR(p.pose.x, 6.5 - 6.0, 1e-9);
  EXPECT_NEAR(p.pose.y, 2.0, 1e-9);
  const auto doors = r.events_of("door");
  ASSERT_EQ(doors.size(), 1u);
  EXPECT_EQ(doors[0].detail, "1");
  EXPECT_NEAR(core::to_seconds(doors[0].t), 1.01 / 0.3, 0.006);
  r.drive(-0.3, -0.3, 5.0);  // and back
  EXPECT_EQ(r.world.robot().module, 0);
  EXPECT_NEAR(r.world.robot().pose.x, 5.0, 1e-9);
  EXPECT_TRUE(r.events_of("bump").empty());
}

TEST(WorldDoors, TheLidarSeesThroughTheDoorIntoTheNextModule) {
  Rig r("door_rays", {0, {4.0, 2.0, 0.0}});
  // Module 1's far wall: x = 5.80 there, 11.80 in module 0's frame.
  EXPECT_NEAR(r.world.lidar_range({0, 0}, 0.0, 12.0), 11.80 - 4.0, 1e-9);
  EXPECT_NEAR(r.world.lidar_range({0, 0}, kPi / 2, 12.0), 3.70 - 2.0, 1e-9);
  EXPECT_NEAR(r.world.lidar_range({0, 0}, kPi, 12.0), 4.0 - 0.25, 1e-9);
  EXPECT_NEAR(r.world.lidar_range({0, 0}, 0.0, 5.0), 5.0, 1e-12);  // capped
}

struct LiftRig : Rig {
  explicit LiftRig(const std::string& name, WorldOptions o = exact())
      : Rig(name, {1, {3.5, 2.5, kPi / 2}}, o) {}
  // Up through the lift door to 0.75 m past its line (y = 4.46), as floorcast run drives.
  void enter() { drive(0.2, 0.2, (4.46 - 2.5) / 0.2); }
};

TEST(WorldLifts, TheCarCarriesTheRobotAfterTheRideNotBefore) {
  LiftRig r("lift");
  r.enter();
  EXPECT_EQ(r.world.robot().module, 1);
  EXPECT_NEAR(r.world.robot().pose.y, 4.46, 1e-9);
  EXPECT_TRUE(r.events_of("bump").empty());
  const double stopped_at = core::to_seconds(r.t);
  r.drive(0, 0, 1.0 + 15.0 - 0.05);  // stopped 1 s: the car leaves; 15 s a floor
  EXPECT_EQ(r.world.robot().module, 1);
  EXPECT_EQ(r.events_of("lift_departed").size(), 1u);
  r.drive(0, 0, 0.1);
  const auto p = r.world.robot();
  EXPECT_EQ(p.module, 2);
  EXPECT_NEAR(p.pose.x, 3.5, 1e-9);  // the same place relative to the other lift door
  EXPECT_NEAR(p.pose.y, 4.46, 1e-9);
  const auto arrived = r.events_of("lift_arrived");
  ASSERT_EQ(arrived.size(), 1u);
  EXPECT_EQ(arrived[0].detail, "2");
  EXPECT_NEAR(core::to_seconds(arrived[0].t) - stopped_at, 16.0, 0.006);
  // Waiting in the arrived car does not send it off again; leaving and re-entering does.
  r.drive(0, 0, 5.0);
  EXPECT_EQ(r.world.robot().module, 2);
  r.drive(-0.2, -0.2, 2.0);
  r.drive(0.2, 0.2, 2.0);
  r.drive(0, 0, 16.1);
  EXPECT_EQ(r.world.robot().module, 1);
}

TEST(WorldLifts, OnlyWhenInsideAndStopped) {
  {
    LiftRig r("lift_door");
    r.drive(0.2, 0.2, (4.0 - 2.5) / 0.2);  // 0.29 m past the door line: not inside
    r.drive(0, 0, 20.0);
    EXPECT_EQ(r.world.robot().module, 1);
  }
  {
    LiftRig r("lift_turning");
    r.enter();
    r.drive(-0.1, 0.1, 20.0);  // inside, turning in place: the wheels are not stopped
    EXPECT_EQ(r.world.robot().module, 1);
  }
  {
    WorldOptions o = exact();
    o.lift_wait_s = 5.0;  // the car's back wall stands in the doorway until it comes
    LiftRig r("lift_wait", o);
    r.drive(0.2, 0.2, (3.45 - 2.5) / 0.2);  // stop 0.26 m short of the door line
    r.drive(0, 0, 1.0);
    r.drive(0.2, 0.2, 1.5);  // too early: blocked by the closed door
    EXPECT_NEAR(r.world.robot().pose.y, 3.71 - 0.17, 2e-4);
    EXPECT_EQ(r.events_of("bump").size(), 1u);
    r.drive(0, 0, 3.0);                      // 5.5 s after the call
    r.drive(0.2, 0.2, (4.46 - 3.54) / 0.2);  // it came: in
    r.drive(0, 0, 16.1);
    EXPECT_EQ(r.world.robot().module, 2);
  }
}

TEST(WorldLifts, ACarBeyondTheGridIsAddedToIt) {
  testing::FixtureBuilding fx("lift_outline", true);
  const auto map = BuildingMap::load(fx.floors, fx.building);
  const auto& g = map.module(1).geometry();
  EXPECT_GE(g.origin_m().y + g.height_m(), 3.71 + 1.2);  // the grid grew to hold the car
  EXPECT_EQ(g.origin_m().x, 0.0);
  World w(map, exact(), {1, {3.5, 2.5, kPi / 2}});
  core::TimePoint t{};
  const auto drive = [&](double l, double r, double s) {
    for (long i = 0, n = std::lround(s / 0.005); i < n; ++i) {
      t += std::chrono::milliseconds(5);
      w.step(t, l, r);
    }
  };
  drive(0.2, 0.2, (4.46 - 2.5) / 0.2);
  EXPECT_NEAR(w.robot().pose.y, 4.46, 1e-9);
  EXPECT_NEAR(w.lidar_range({0, 0}, 0.0, 12.0), 4.91 - 4.46, 1e-9);      // the back wall
  EXPECT_NEAR(w.lidar_range({0, 0}, -kPi / 2, 12.0), 4.09 - 3.5, 1e-9);  // the right wall
  drive(0, 0, 16.1);
  EXPECT_EQ(w.robot().module, 2);
  for (const auto& e : w.take_events()) EXPECT_NE(e.kind, "bump") << e.detail;
}

TEST(WorldPeople, PeopleWalkAtHalfAMetreASecondAndBlockRays) {
  WorldOptions o = exact();
  o.people_per_module = 1;
  Rig r("people", {0, {1.0, 2.0, 0.0}}, o);
  const auto before = r.world.people(0);
  ASSERT_EQ(before.size(), 1u);
  EXPECT_GT(core::norm(before[0].position - core::Vec2{1.0, 2.0}), 1.5);
  r.drive(0, 0, 1.0);
  const auto after = r.world.people(0);
  const double walked = core::norm(after[0].position - before[0].position);
  EXPECT_LE(walked, 0.5 + 1e-9);
  EXPECT_GT(walked, 0.0);
  // The LIDAR sees the person's disc, not the wall behind it.
  const core::Vec2 d = after[0].position - core::Vec2{1.0, 2.0};
  const double bearing = std::atan2(d.y, d.x);
  EXPECT_NEAR(r.world.lidar_range({0, 0}, bearing, 12.0), core::norm(d) - 0.25, 1e-6);
  EXPECT_EQ(r.world.people(1).size(), 1u);
}

TEST(WorldKidnap, TheRobotIsElsewhereAtOnceAndNeverInAWall) {
  Rig r("kidnap", {0, {1.0, 2.0, 0.0}});
  r.drive(0.2, 0.2, 1.0);
  r.world.kidnap(r.t, {1, {2.0, 1.5, 1.0}});
  const auto p = r.world.robot();
  EXPECT_EQ(p.module, 1);
  EXPECT_EQ(p.pose.x, 2.0);
  EXPECT_EQ(p.pose.theta, 1.0);
  const auto k = r.events_of("kidnap");
  ASSERT_EQ(k.size(), 1u);
  EXPECT_EQ(k[0].detail, "1 2.0000 1.5000 1.0000");
  EXPECT_THROW(r.world.kidnap(r.t, {1, {0.2, 1.0, 0.0}}), core::Error);
  EXPECT_THROW(r.world.kidnap(r.t, {9, {2.0, 1.5, 0.0}}), core::Error);
}

TEST(WorldStart, AStartInAWallOrAnUnknownModuleIsRefused) {
  testing::FixtureBuilding fx("start");
  const auto map = BuildingMap::load(fx.floors, fx.building);
  try {
    World w(map, exact(), {0, {0.3, 2.0, 0.0}});
    FAIL();
  } catch (const core::Error& e) {
    EXPECT_NE(std::string(e.what()).find("start 0:0.3,2 is in a wall"), std::string::npos)
        << e.what();
  }
  try {
    World w(map, exact(), {5, {1.0, 2.0, 0.0}});
    FAIL();
  } catch (const core::Error& e) {
    EXPECT_NE(std::string(e.what()).find("unknown module 5"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace floorcast::sim_world
