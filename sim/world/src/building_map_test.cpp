// The static building: doorways opened in the grids, the lift car placed on the right side,
// cells beyond a grid looked up through the doors.
#include "floorcast/sim_world/building_map.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "fixture.hpp"
#include "floorcast/core/error.hpp"

namespace floorcast::sim_world {
namespace {

using artifacts::Cell;

TEST(BuildingMap, OpensTheDoorwaySealAndKeepsTheJambs) {
  testing::FixtureBuilding fx("doorway");
  const auto map = BuildingMap::load(fx.floors, fx.building);
  const auto& m0 = map.module(0).grid();
  // Column 120 (x 6.00..6.05) sealed the gap rows 29..51 (y 1.45..2.60) in grid.h5.
  for (int r = 29; r <= 51; ++r) EXPECT_EQ(m0.at({r, 120}), Cell::Free) << "row " << r;
  EXPECT_EQ(m0.at({28, 120}), Cell::Occupied);
  EXPECT_EQ(m0.at({52, 120}), Cell::Occupied);
  EXPECT_EQ(m0.at({10, 120}), Cell::Occupied);
  const auto& m1 = map.module(1).grid();
  for (int r = 29; r <= 51; ++r) EXPECT_EQ(m1.at({r, 0}), Cell::Free) << "row " << r;
  EXPECT_EQ(m1.at({28, 0}), Cell::Occupied);
  EXPECT_EQ(map.module(1).doors().size(), 1u);
  EXPECT_NEAR(map.module(0).doors()[0].shift.x, -6.0, 1e-12);
}

TEST(BuildingMap, CellsBeyondTheGridAreTheNextModulesThroughItsDoors) {
  testing::FixtureBuilding fx("beyond");
  const auto map = BuildingMap::load(fx.floors, fx.building);
  EXPECT_FALSE(map.blocked(0, {40, 121}));  // module 1's doorway, column 1
  EXPECT_FALSE(map.blocked(0, {40, 130}));  // module 1's room
  EXPECT_TRUE(map.blocked(0, {10, 121}));   // module 1's left wall
  EXPECT_TRUE(map.blocked(0, {-1, 40}));    // below everything
  EXPECT_TRUE(map.blocked(2, {40, -1}));    // module 2 has no door there
  // A ray along the doorway leaves module 0's grid at x = 6.05.
  const auto hit = map.cast(0, {5.0, 2.0}, {1, 0}, 12.0);
  EXPECT_NEAR(hit.range_m, 1.05, 1e-9);
  EXPECT_TRUE(hit.left_grid);
  const auto wall = map.cast(0, {5.0, 1.0}, {1, 0}, 12.0);
  EXPECT_NEAR(wall.range_m, 0.70, 1e-9);
  EXPECT_FALSE(wall.left_grid);
}

TEST(BuildingMap, TheLiftCarStandsBehindItsDoorAwayFromTheMesh) {
  testing::FixtureBuilding fx("car");
  const auto map = BuildingMap::load(fx.floors, fx.building);
  ASSERT_EQ(map.module(1).cars().size(), 1u);
  const LiftCar& car = map.module(1).cars()[0];
  EXPECT_NEAR(car.n.x, 0.0, 1e-12);
  EXPECT_NEAR(car.n.y, 1.0, 1e-12);  // up, into the shaft
  EXPECT_NEAR(car.width_m, 0.98 + 0.2, 1e-9);
  EXPECT_NEAR(car.corner.x, 2.91, 1e-9);
  EXPECT_NEAR(car.corner.y, 3.71, 1e-9);
  ASSERT_EQ(car.destinations.size(), 1u);
  EXPECT_EQ(car.destinations[0].module, 2);
  EXPECT_EQ(car.destinations[0].floors, 1);
  EXPECT_EQ(car.destinations[0].car, 0);
  EXPECT_TRUE(car.inside({3.5, 4.46}));
  EXPECT_FALSE(car.inside({3.5, 4.0}));   // 0.29 m behind the door line: not yet
  EXPECT_FALSE(car.inside({3.5, 5.0}));   // beyond the back wall
  EXPECT_FALSE(car.inside({2.8, 4.46}));  // beside it
  // Module 2's drawn free space runs into the shaft: the enclosed side decides.
  ASSERT_EQ(map.module(2).cars().size(), 1u);
  EXPECT_NEAR(map.module(2).cars()[0].n.y, 1.0, 1e-12);
  EXPECT_EQ(map.module(2).cars()[0].destinations[0].module, 1);
}

TEST(BuildingMap, RefusesAnUnknownModuleAndAMissingGrid) {
  testing::FixtureBuilding fx("refuse");
  const auto map = BuildingMap::load(fx.floors, fx.building);
  try {
    (void)map.module(7);
    FAIL();
  } catch (const core::Error& e) {
    EXPECT_NE(std::string(e.what()).find("unknown module 7 (the building has modules 0, 1, 2)"),
              std::string::npos)
        << e.what();
  }
  std::filesystem::remove(fx.floors / "01" / "grid.h5");
  try {
    (void)BuildingMap::load(fx.floors, fx.building);
    FAIL();
  } catch (const core::Error& e) {
    EXPECT_NE(std::string(e.what()).find("make floors"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace floorcast::sim_world
