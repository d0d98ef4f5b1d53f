// The world on the campus of data/ (`make floors`; skipped when its floors are absent): the
// doors and the lift shafts of the real drawings are passable where the route graph says.
// FLOORCAST_CAMPUS_FLOORS overrides the floors directory (e.g. a main checkout's build/floors).
#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>
#include <numbers>

#include "floorcast/sim_world/world.hpp"

namespace floorcast::sim_world {
namespace {

std::filesystem::path campus_floors() {
  if (const char* env = std::getenv("FLOORCAST_CAMPUS_FLOORS")) return env;
  return FLOORCAST_FLOORS_DIR;
}

struct Campus : ::testing::Test {
  static std::unique_ptr<BuildingMap> map;
  static void SetUpTestSuite() {
    if (std::filesystem::exists(campus_floors() / "14" / "grid.h5"))
      map = std::make_unique<BuildingMap>(BuildingMap::load(campus_floors(), FLOORCAST_BUILDING));
  }
  static void TearDownTestSuite() { map.reset(); }
  void SetUp() override {
    if (!map) GTEST_SKIP() << "no campus floors in " << campus_floors() << " (make floors)";
  }
  static void drive(World& w, core::TimePoint& t, double l, double r, double s) {
    for (long i = 0, n = std::lround(s / 0.005); i < n; ++i) {
      t += std::chrono::milliseconds(5);
      w.step(t, l, r);
    }
  }
  static WorldOptions exact() {
    WorldOptions o;
    o.slip_sigma = 0;
    o.encoder_noise_m = 0;
    return o;
  }
};
std::unique_ptr<BuildingMap> Campus::map;

int count(std::vector<WorldEvent> events, const std::string& kind) {
  int n = 0;
  for (const auto& e : events) n += e.kind == kind;
  return n;
}

TEST_F(Campus, TheDoorFromTheEntranceHallLeadsIntoTheOfficeWing) {
  World w(*map, exact(), {0, {39.0, 10.01, 0.0}});
  core::TimePoint t{};
  drive(w, t, 0.3, 0.3, 5.0);  // 1.5 m through the door at x = 40.01
  const auto p = w.robot();
  EXPECT_EQ(p.module, 1);
  EXPECT_NEAR(p.pose.x, 40.5 - 40.0, 1e-9);
  const auto events = w.take_events();
  EXPECT_EQ(count(events, "door"), 1);
  EXPECT_EQ(count(events, "bump"), 0);
  // And the LIDAR looks back through it into the hall.
  EXPECT_GT(w.lidar_range({0, 0}, std::numbers::pi, 12.0), 2.0);
}

TEST_F(Campus, TheLiftInTheLectureCentreRisesToTheUpperLevel) {
  // Below lift l02-07's door (y = 13.51, x 38.61..39.61), facing it; in 0.75 m past the line.
  World w(*map, exact(), {2, {39.11, 12.6, std::numbers::pi / 2}});
  core::TimePoint t{};
  drive(w, t, 0.2, 0.2, (14.26 - 12.6) / 0.2);
  EXPECT_EQ(count(w.take_events(), "bump"), 0);
  drive(w, t, 0, 0, 16.1);
  const auto p = w.robot();
  EXPECT_EQ(p.module, 7);
  EXPECT_NEAR(p.pose.y, 14.26, 1e-9);
  // Out again on the upper level, backwards, without touching the car or the jambs.
  drive(w, t, -0.2, -0.2, 0.75 / 0.2 + 1.0);
  EXPECT_EQ(count(w.take_events(), "bump"), 0);
  EXPECT_LT(w.robot().pose.y, 13.51);  // back past the door line
  // Into the car on module 7 again: it goes on up to module 12, not back to 2.
  drive(w, t, 0.2, 0.2, (14.26 - w.robot().pose.y) / 0.2);
  drive(w, t, 0, 0, 16.1);
  EXPECT_EQ(w.robot().module, 12);
}

// Every lift door of the campus: in from 0.9 m before its line, as floorcast run drives, without
// a bump, and carried to a module on another floor.
TEST_F(Campus, EveryLiftCarCanBeEnteredAndRidden) {
  int cars = 0;
  for (const auto& m : map->modules())
    for (const auto& car : m.cars()) {
      ++cars;
      const core::Vec2 mid = 0.5 * (car.a + car.b);
      const core::Vec2 from = mid - 0.9 * car.n;
      World w(*map, exact(), {m.id(), {from.x, from.y, std::atan2(car.n.y, car.n.x)}});
      core::TimePoint t{};
      drive(w, t, 0.2, 0.2, 1.65 / 0.2);
      drive(w, t, 0, 0, 1.0 + 15.0 * 2 + 0.1);
      const auto events = w.take_events();
      EXPECT_EQ(count(events, "bump"), 0) << car.id << " in module " << m.id();
      EXPECT_EQ(count(events, "lift_arrived"), 1) << car.id << " in module " << m.id();
      EXPECT_NE(map->module(w.robot().module).floor(), m.floor()) << car.id;
    }
  EXPECT_EQ(cars, 6);  // 4 lift portals; modules 7 and 9 have one car for their two
}

}  // namespace
}  // namespace floorcast::sim_world
