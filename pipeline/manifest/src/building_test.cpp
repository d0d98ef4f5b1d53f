#include "floorcast/manifest/building.hpp"

#include <gtest/gtest.h>

#include "floorcast/core/error.hpp"
#include "floorcast/testing/testing.hpp"

namespace floorcast::manifest {
namespace {

class BuildingTest : public ::testing::Test {
 protected:
  void SetUp() override {
    std::filesystem::create_directories(dir / "modules/00");
    std::filesystem::create_directories(dir / "modules/01");
    testing::write_text(dir / "modules/00/plan.png", "png");
    testing::write_text(dir / "modules/01/plan.png", "png");
    testing::write_text(dir / "modules/01/walls.csv", "0,0\n1,0\n1,1\n");
  }
  std::filesystem::path write(const std::string& yaml) {
    const auto p = dir / "building.yaml";
    testing::write_text(p, yaml);
    return p;
  }
  std::string error_of(const std::string& yaml) {
    try {
      load_building(write(yaml));
    } catch (const core::Error& e) {
      return e.what();
    }
    return "";
  }
  testing::TempDir dir;
};

constexpr const char* kGood = R"(format_version: 1
name: test campus
robot_radius_m: 0.17
clearance_m: 0.03
defaults:
  pixel_size_m: 0.01
  resolution_m: 0.05
  csv_units: cm
modules:
  - id: 1
    name: Lecture hall
    plan: modules/01/plan.png
    walls: modules/01/walls.csv
    floor: 1
    seeds: [[2.0, 3.5], [4, 4]]
    building_offset_m: [50, 0]
  - id: 0
    plan: modules/00/plan.png
    csv_units: mm
    origin_m: [1.5, -2]
portals:
  - id: d00-01
    kind: door
    from: {module: 0, segment: [[10, 1], [10, 2]]}
    to:   {module: 1, segment: [[0, 1], [0, 2]]}
)";

TEST_F(BuildingTest, ParsesEveryField) {
  const Building b = load_building(write(kGood));
  EXPECT_EQ(b.name, "test campus");
  ASSERT_EQ(b.modules.size(), 2u);
  EXPECT_EQ(b.modules[0].id, 0);  // sorted by id
  const ModuleSpec& m1 = b.module(1);
  EXPECT_EQ(m1.name, "Lecture hall");
  EXPECT_EQ(m1.csv_units, LengthUnit::Centimetre);  // from defaults
  EXPECT_EQ(m1.floor, 1);
  ASSERT_EQ(m1.seeds.size(), 2u);
  EXPECT_DOUBLE_EQ(m1.seeds[1].x, 4.0);
  EXPECT_TRUE(m1.walls.has_value());
  EXPECT_EQ(m1.plan, dir / "modules/01/plan.png");
  EXPECT_DOUBLE_EQ(m1.building_offset_m.x, 50.0);
  const ModuleSpec& m0 = b.module(0);
  EXPECT_EQ(m0.csv_units, LengthUnit::Millimetre);
  ASSERT_TRUE(m0.origin_m.has_value());
  EXPECT_DOUBLE_EQ(m0.origin_m->x, 1.5);
  EXPECT_FALSE(m0.walls.has_value());
  EXPECT_THROW(b.module(7), core::Error);
  const auto ps = b.portals_of(1);
  ASSERT_EQ(ps.size(), 1u);
  EXPECT_EQ(ps[0].target_module, 0);
  EXPECT_DOUBLE_EQ(ps[0].a.x, 0.0);
  EXPECT_EQ(b.portals_of(0)[0].target_module, 1);
}

TEST_F(BuildingTest, UnknownKeyIsNamedWithItsLine) {
  std::string y = kGood;
  y.replace(y.find("    floor: 1"), 12, "    flor: 1");
  const std::string e = error_of(y);
  EXPECT_NE(e.find("building.yaml:14"), std::string::npos) << e;
  EXPECT_NE(e.find("modules[0].flor"), std::string::npos) << e;
  EXPECT_NE(e.find("unknown key"), std::string::npos) << e;
}

TEST_F(BuildingTest, BadValuesAreNamed) {
  auto with = [&](const std::string& from, const std::string& to) {
    std::string y = kGood;
    y.replace(y.find(from), from.size(), to);
    return error_of(y);
  };
  EXPECT_NE(with("pixel_size_m: 0.01", "pixel_size_m: abc").find("defaults.pixel_size_m"),
            std::string::npos);
  EXPECT_NE(with("pixel_size_m: 0.01", "pixel_size_m: .nan").find("finite"), std::string::npos);
  EXPECT_NE(with("pixel_size_m: 0.01", "pixel_size_m: -1").find("> 0"), std::string::npos);
  EXPECT_NE(with("csv_units: cm", "csv_units: inch").find("expected mm, cm or m"),
            std::string::npos);
  EXPECT_NE(with("floor: 1", "floor: [1]").find("modules[0].floor"), std::string::npos);
  EXPECT_NE(with("modules/01/plan.png", "modules/01/nope.png").find("does not exist"),
            std::string::npos);
  EXPECT_NE(with("kind: door", "kind: window").find("expected door or lift"), std::string::npos);
  EXPECT_NE(with("{module: 1,", "{module: 5,").find("no module 5"), std::string::npos);
  EXPECT_NE(with("- id: 0", "- id: 1").find("appears twice"), std::string::npos);
  EXPECT_NE(with("seeds: [[2.0, 3.5], [4, 4]]", "seeds: [[2.0]]").find("[x, y]"),
            std::string::npos);
  EXPECT_NE(with("resolution_m: 0.05", "resolution_m: 0.001").find("finer"), std::string::npos);
  EXPECT_NE(with("format_version: 1", "format_version: 2").find("format_version"),
            std::string::npos);
  EXPECT_NE(with("name: test campus\n", "").find("missing key 'name'"), std::string::npos);
  EXPECT_NE(error_of("modules: [\n").find("YAML syntax error"), std::string::npos);
  // The ink of a coloured print: #rrggbb (a list) or auto.
  EXPECT_NE(with("pixel_size_m: 0.01", "pixel_size_m: 0.01\n  ink: '#00ff0'").find("defaults.ink"),
            std::string::npos);
  EXPECT_NE(with("pixel_size_m: 0.01", "pixel_size_m: 0.01\n  ink: '#ffffff'").find("paper"),
            std::string::npos);
  EXPECT_NE(with("pixel_size_m: 0.01", "pixel_size_m: 0.01\n  ink_tolerance: 500").find("[1, 200]"),
            std::string::npos);
}

TEST_F(BuildingTest, InkKeysAreRead) {
  std::string y = kGood;
  y.replace(y.find("pixel_size_m: 0.01"), 18,
            "pixel_size_m: 0.01\n  ink: '#1e3ca0, #000000'\n  ink_tolerance: 30");
  const Building b = load_building(write(y));
  const ModuleSpec& m = b.module(0);
  ASSERT_EQ(m.ink.size(), 2u);
  EXPECT_EQ(m.ink[0].hex(), "#1e3ca0");
  EXPECT_FALSE(m.ink_auto);
  EXPECT_EQ(m.ink_tolerance, 30);
  std::string a = kGood;
  a.replace(a.find("pixel_size_m: 0.01"), 18, "pixel_size_m: 0.01\n  ink: auto");
  EXPECT_TRUE(load_building(write(a)).module(0).ink_auto);
}

TEST_F(BuildingTest, DuplicateKeyIsRefusedNamingBothLines) {
  // Top level: the second robot_radius_m (line 4) was meant; YAML would read the first.
  const std::string top = error_of(
      "format_version: 1\nname: t\nrobot_radius_m: 0.17\nrobot_radius_m: 0.25\nmodules: []\n");
  EXPECT_NE(top.find("building.yaml:4: duplicate key 'robot_radius_m' (first at line 3)"),
            std::string::npos)
      << top;
  // Inside a module of the list: named by its path.
  const std::string nested = error_of(
      "format_version: 1\nname: t\nmodules:\n  - id: 0\n    plan: modules/00/plan.png\n"
      "    seeds: [[1, 1]]\n    seeds: [[2, 2]]\n");
  EXPECT_NE(nested.find(":7: duplicate key 'modules[0].seeds' (first at line 6)"),
            std::string::npos)
      << nested;
  EXPECT_EQ(error_of(kGood), "");
}

}  // namespace
}  // namespace floorcast::manifest
