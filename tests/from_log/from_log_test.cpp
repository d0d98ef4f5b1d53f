// `map-tools from-log` end to end, as a user runs it: a floorcast log written by the logs
// library (below both sides) rendered by the toolchain into grid.h5. Lives here, not in either
// component, because it joins the toolchain's command with the runtime's test log.
#include <gtest/gtest.h>
#include <sys/wait.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "floorcast/artifacts/occupancy_grid.hpp"
#include "floorcast/logs/log.hpp"
#include "floorcast/replay_testing/synthetic_log.hpp"
#include "floorcast/testing/testing.hpp"

namespace floorcast {
namespace {

using CliRun = testing::CommandResult;

CliRun run(const std::string& args, const floorcast::testing::TempDir& dir) {
  return testing::run_command(MAPTOOLS_EXE, args, dir);
}

// The log's scans at its reference poses -> grid.h5: the room's walls occupied, its inside free.
TEST(MapToolsFromLog, RendersALogIntoGridH5) {
  floorcast::testing::TempDir dir;
  const auto g = replay::testing::small_room();
  logs::write_floorcast_log_file(dir / "drive.log", replay::testing::drive_log(g));
  const std::string d = dir.path().string();
  CliRun r = run("from-log " + d + "/drive.log --out " + d + "/map --res 10cm", dir);
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_NE(r.out.find("60 scans"), std::string::npos) << r.out;
  const artifacts::GridFile f = artifacts::read_grid_file(dir / "map" / "grid.h5");
  EXPECT_TRUE(std::filesystem::exists(dir / "map" / "preview.png"));
  const auto& G = f.grid.geometry();
  EXPECT_NEAR(G.resolution_m(), 0.1, 1e-12);
  auto at = [&](core::Vec2 p) { return f.grid.at(G.cell_of(p)); };
  // small_room: origin (2, -1), 70 x 50 cells at 10 cm with a border wall; the robot starts
  // at (3, 0) heading +x.
  EXPECT_EQ(at({3.5, 0.0}), artifacts::Cell::Free);
  EXPECT_EQ(at({8.95, 0.0}), artifacts::Cell::Occupied);  // the east wall
  EXPECT_EQ(f.provenance.generator.rfind("map-tools from-log", 0), 0u);
  r = run("from-log " + d + "/missing.log --out " + d + "/m2", dir);
  EXPECT_EQ(r.code, 1);
}

}  // namespace
}  // namespace floorcast
