#include "floors.hpp"

#include <gtest/gtest.h>

#include <fstream>
#include <set>
#include <thread>

#include "floorcast/core/error.hpp"
#include "floorcast/testing/testing.hpp"

namespace floorcast::floors {
namespace {

// Tests run in tools/floors (floorcast_test's working directory).
const std::filesystem::path kRepo = std::filesystem::path("..") / "..";

std::string read(const std::filesystem::path& p) {
  std::ifstream in(p);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

TEST(ShippedManifests, CampusLoadsWithFifteenModulesAndARouteFromZeroToFourteen) {
  const manifest::Building b = manifest::load_building(kRepo / "data" / "building.yaml");
  ASSERT_EQ(b.modules.size(), 15u);
  std::set<int> reached{0};
  std::vector<int> todo{0};
  while (!todo.empty()) {
    const int m = todo.back();
    todo.pop_back();
    for (const artifacts::Portal& p : b.portals_of(m)) {
      if (reached.insert(p.target_module).second) todo.push_back(p.target_module);
    }
  }
  EXPECT_EQ(reached.size(), 15u);
  bool lift = false;
  for (const manifest::PortalSpec& p : b.portals)
    lift = lift || p.kind == artifacts::PortalKind::Lift;
  EXPECT_TRUE(lift);
  for (const manifest::ModuleSpec& m : b.modules) {
    EXPECT_TRUE(m.walls.has_value()) << m.id;
    EXPECT_FALSE(m.seeds.empty()) << m.id;
  }
}

TEST(ShippedManifests, PipelineFixtureLoads) {
  const manifest::Building b =
      manifest::load_building(kRepo / "tests" / "pipeline" / "fixture" / "building.yaml");
  EXPECT_EQ(b.modules.size(), 2u);
}

TEST(ModuleParameters, AnEditChangesOnlyThatModulesText) {
  testing::TempDir dir;
  const auto src = kRepo / "tests" / "pipeline" / "fixture";
  std::filesystem::copy(src, dir.path() / "b", std::filesystem::copy_options::recursive);
  const auto yaml = dir.path() / "b" / "building.yaml";
  const manifest::Building before = manifest::load_building(yaml);
  std::string text = read(yaml);
  const auto at = text.find("seeds: [[2.21, 0.81]]");
  ASSERT_NE(at, std::string::npos);
  text.replace(at, 21, "seeds: [[2.25, 0.81]]");
  testing::write_text(yaml, text);
  const manifest::Building after = manifest::load_building(yaml);
  EXPECT_EQ(module_parameters(before, 0), module_parameters(after, 0));
  EXPECT_NE(module_parameters(before, 1), module_parameters(after, 1));
  // manifest::Building-wide values reach every module.
  const auto r = text.find("robot_radius_m: 0.17");
  text.replace(r, 20, "robot_radius_m: 0.18");
  testing::write_text(yaml, text);
  const manifest::Building wider = manifest::load_building(yaml);
  EXPECT_NE(module_parameters(after, 0), module_parameters(wider, 0));
  EXPECT_NE(module_parameters(after, 1), module_parameters(wider, 1));
}

TEST(WritePlan, RewritesOnlyChangedStampsAndListsModules) {
  testing::TempDir dir;
  const auto yaml = kRepo / "tests" / "pipeline" / "fixture" / "building.yaml";
  EXPECT_EQ(write_plan(yaml, dir.path()), 2);
  const auto stamp = dir.path() / "01" / "module.params";
  const auto t0 = std::filesystem::last_write_time(stamp);
  EXPECT_EQ(write_plan(yaml, dir.path()), 0);
  EXPECT_EQ(std::filesystem::last_write_time(stamp), t0);
  const std::string mk = read(dir.path() / ".plan.mk");
  EXPECT_NE(mk.find("FLOORS_ALL := 00 01\n"), std::string::npos);
  EXPECT_NE(mk.find("FLOORS_NN_1 := 01\n"), std::string::npos);
  EXPECT_NE(mk.find("FLOORS_NN_01 := 01\n"), std::string::npos);
  EXPECT_NE(mk.find("modules/01/plan.png\n"), std::string::npos);
  // Sources are absolute even from a relative manifest path (make and the bundle need that).
  const auto at = mk.find("FLOORS_PLAN_00 := ");
  ASSERT_NE(at, std::string::npos);
  EXPECT_EQ(mk[at + 18], '/');
}

TEST(WriteIfChanged, KeepsTheFileWhenEqual) {
  testing::TempDir dir;
  const auto p = dir / "x";
  EXPECT_TRUE(write_if_changed(p, "a"));
  EXPECT_FALSE(write_if_changed(p, "a"));
  EXPECT_TRUE(write_if_changed(p, "b"));
  EXPECT_EQ(read(p), "b");
}

TEST(ModuleDirName, IsTwoDigits) {
  EXPECT_EQ(module_dir_name(3), "03");
  EXPECT_EQ(module_dir_name(14), "14");
  EXPECT_THROW(module_dir_name(-1), core::Error);
}

TEST(ReadStats, NamesTheMissingArtifact) {
  testing::TempDir dir;
  try {
    (void)read_stats(dir.path());
    FAIL() << "expected an error";
  } catch (const core::Error& e) {
    EXPECT_NE(std::string(e.what()).find("grid.h5"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace floorcast::floors
