#include "floorcast/console/site.hpp"

#include <gtest/gtest.h>

#include <chrono>
#include <cstdlib>
#include <iostream>

#include "fixture.hpp"
#include "floorcast/console/api.hpp"
#include "floorcast/core/error.hpp"
#include "floorcast/testing/testing.hpp"

namespace floorcast::console {
namespace {

using floorcast::testing::TempDir;
using floorcast::testing::write_text;

// A building.yaml naming the fixture's two modules (their plans only need to exist).
void write_building(const TempDir& dir) {
  write_text(dir / "plan.png", "");
  write_text(dir / "building.yaml", R"(format_version: 1
name: fixture
modules:
  - id: 0
    name: "Test hall"
    plan: plan.png
    floor: 0
  - id: 1
    name: "Upper room"
    plan: plan.png
    floor: 1
portals:
  - id: lift-a
    kind: lift
    from: {module: 0, segment: [[9.9, 4.0], [9.9, 5.0]]}
    to: {module: 1, segment: [[7.9, 3.0], [7.9, 4.0]]}
)");
}

TEST(Site, LoadsFloorsAndBuilding) {
  TempDir dir;
  testing::write_fixture_site(dir / "floors");
  write_building(dir);
  const Site site = Site::load(dir / "floors", dir / "building.yaml");
  EXPECT_EQ(site.name(), "fixture");
  ASSERT_EQ(site.modules().size(), 2u);
  const SiteModule* upper = site.find(1);
  ASSERT_NE(upper, nullptr);
  EXPECT_EQ(upper->name, "Upper room");
  EXPECT_EQ(upper->floor, 1);
  EXPECT_EQ(upper->geometry.rows(), 80);
  EXPECT_EQ(upper->geometry.cols(), 120);
  EXPECT_EQ(upper->geometry.origin_m(), (core::Vec2{2.0, 1.0}));
  EXPECT_EQ(upper->grid_file, dir / "floors" / "01" / "grid.h5");
  EXPECT_EQ(site.find(2), nullptr);
  EXPECT_EQ(site.floors(), (std::vector<int>{0, 1}));
  ASSERT_EQ(site.portals().size(), 1u);
  EXPECT_EQ(site.portals()[0].kind, "lift");
  EXPECT_EQ(site.portals()[0].module_b, 1);
  EXPECT_EQ(site.portals()[0].b1, (core::Vec2{7.9, 4.0}));
}

TEST(Site, LoadsABundleLayout) {
  TempDir dir;
  testing::write_fixture_site(dir / "floors");
  std::filesystem::create_directories(dir / "data");
  TempDir unused;
  write_building(unused);
  std::filesystem::copy(unused / "building.yaml", dir / "data" / "building.yaml");
  std::filesystem::copy(unused / "plan.png", dir / "data" / "plan.png");
  EXPECT_EQ(Site::load_bundle(dir.path()).modules().size(), 2u);
}

TEST(Site, RefusesAMissingGridNamingMakeFloors) {
  TempDir dir;
  testing::write_fixture_site(dir / "floors");
  std::filesystem::remove(dir / "floors" / "01" / "grid.h5");
  write_building(dir);
  try {
    Site::load(dir / "floors", dir / "building.yaml");
    FAIL() << "accepted";
  } catch (const core::Error& e) {
    EXPECT_EQ(std::string(e.what()),
              (dir / "floors" / "01" / "grid.h5").string() +
                  ": no occupancy grid for module 1 (make floors builds it)");
  }
}

TEST(Site, RefusesDuplicateModulesAndForeignPortals) {
  const core::GridGeometry g(10, 10, 0.05);
  EXPECT_THROW(Site("x", {{1, "a", 0, g, "a.h5"}, {1, "b", 0, g, "b.h5"}}), core::Error);
  EXPECT_THROW(Site("x", {{1, "a", 0, g, "a.h5"}}, {{"p", "door", 1, 2, {}, {}, {}, {}}}),
               core::Error);
}

// The campus (`make floors`; FLOORCAST_FLOORS overrides the build's floors directory): every
// module's geometry, and module 0's picture, as `floorcast run --http` serves them.
TEST(Site, LoadsTheCampus) {
  std::filesystem::path floors = FLOORCAST_FLOORS_DIR;
  if (const char* env = std::getenv("FLOORCAST_FLOORS"); env && *env) floors = env;
  if (!std::filesystem::exists(floors / "14" / "grid.h5"))
    GTEST_SKIP() << "no campus floors in " << floors << " (make floors)";
  const auto t0 = std::chrono::steady_clock::now();
  const Site site = Site::load(floors, FLOORCAST_BUILDING);
  const double load_s =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  ASSERT_EQ(site.modules().size(), 15u);
  EXPECT_EQ(site.modules().front().name, "Entrance hall");
  EXPECT_GE(site.floors().size(), 2u);
  EXPECT_FALSE(site.portals().empty());
  const auto grid = artifacts::read_grid_file(site.find(0)->grid_file).grid;
  const auto png = map_png(grid);
  EXPECT_GT(png.size(), 1000u);
  std::cout << "campus site: 15 modules loaded in " << load_s << " s; module 0's map "
            << grid.geometry().cols() << " x " << grid.geometry().rows() << " cells, " << png.size()
            << " bytes of PNG\n";
}

}  // namespace
}  // namespace floorcast::console
