// The `floorcast` command end to end: it is run as a process, as a user runs it.
#include <gtest/gtest.h>
#include <sys/wait.h>

#include <cstdlib>
#include <fstream>
#include <sstream>

#include "../replay/src/synthetic_log.hpp"
#include "../replay/src/table_file.hpp"
#include "floorcast/artifacts/occupancy_grid.hpp"
#include "floorcast/logs/track.hpp"
#include "floorcast/mcl/config.hpp"
#include "floorcast/testing/testing.hpp"

namespace floorcast {
namespace {

struct CliRun {
  int code;
  std::string out, err;
};

CliRun run(const std::string& args, const floorcast::testing::TempDir& dir,
           const std::string& exe = FLOORCAST_EXE) {
  const std::string out = (dir / "stdout").string(), err = (dir / "stderr").string();
  const int status = std::system((exe + " " + args + " >" + out + " 2>" + err).c_str());
  auto slurp = [](const std::string& p) {
    std::ifstream in(p);
    std::stringstream ss;
    ss << in.rdbuf();
    return ss.str();
  };
  return {WIFEXITED(status) ? WEXITSTATUS(status) : -1, slurp(out), slurp(err)};
}

TEST(FloorcastCli, PrintConfigShowsEffectiveValuesThatParseBack) {
  floorcast::testing::TempDir dir;
  const CliRun r = run("replay --print-config --set particles.count=800 --set sensor.mount_yaw_deg=90", dir);
  ASSERT_EQ(r.code, 0) << r.err;
  const mcl::MclConfig c = mcl::parse_config_yaml(r.out, "printed");
  EXPECT_EQ(c.particles.count, 800);
  EXPECT_NEAR(c.sensor.mount_yaw_rad, M_PI / 2, 1e-9);
}

TEST(FloorcastCli, ErrorsAreOneLineAndExitOne) {
  floorcast::testing::TempDir dir;
  CliRun r = run("replay --rays " + (dir / "missing.h5").string() + " --log x --out " +
                  (dir / "t.csv").string(), dir);
  EXPECT_EQ(r.code, 1);
  EXPECT_EQ(r.err.rfind("floorcast: ", 0), 0u) << r.err;
  EXPECT_FALSE(std::filesystem::exists(dir / "t.csv"));
  r = run("replay --print-config --set sensor.z_hit=0.5", dir);
  EXPECT_EQ(r.code, 1);
  EXPECT_NE(r.err.find("z_hit"), std::string::npos) << r.err;
  r = run("replay --print-config --set sensor.nope=1", dir);
  EXPECT_EQ(r.code, 1);
  EXPECT_NE(r.err.find("sensor.nope"), std::string::npos) << r.err;
  r = run("replay --global --initial 1,2,3 --print-config", dir);
  EXPECT_NE(r.code, 0);  // CLI11: --global excludes --initial
}

TEST(FloorcastCli, ReplayEvalAndCalibrateEndToEnd) {
  floorcast::testing::TempDir dir;
  const auto g = replay::testing::small_room();
  const mcl::testing::InMemoryTable t(g, 360, 12.0, 0.001);
  replay::testing::write_table_file(dir / "rays.h5", t);
  logs::write_floorcast_log_file(dir / "drive.log", replay::testing::drive_log(g));
  const std::string d = dir.path().string();
  CliRun r = run("replay --rays " + d + "/rays.h5 --log " + d + "/drive.log --out " + d +
                  "/track.csv --set gating.min_distance_m=0",
              dir);
  ASSERT_EQ(r.code, 0) << r.err;
  const auto track = logs::read_track_file(dir / "track.csv");
  EXPECT_EQ(track.size(), 60u);
  r = run("eval " + d + "/track.csv --reference " + d + "/drive.log", dir);
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_NE(r.out.find("converged: yes"), std::string::npos) << r.out;
  const auto pos = r.out.find("position_rmse_m: ");
  ASSERT_NE(pos, std::string::npos);
  EXPECT_LT(std::stod(r.out.substr(pos + 17)), 0.05) << r.out;
  r = run("calibrate-sensor --rays " + d + "/rays.h5 --log " + d + "/drive.log --out " + d + "/calib.yaml", dir);
  ASSERT_EQ(r.code, 0) << r.err;
  const mcl::MclConfig c = mcl::load_config_file(d + "/calib.yaml");
  EXPECT_NO_THROW(c.validate());
  EXPECT_GT(c.sensor.z_hit, 0.5);
}

#ifdef MAPTOOLS_EXE
// The log's scans at its reference poses -> grid.h5: the room's walls occupied, its inside free.
TEST(MapToolsFromLog, RendersALogIntoGridH5) {
  floorcast::testing::TempDir dir;
  const auto g = replay::testing::small_room();
  logs::write_floorcast_log_file(dir / "drive.log", replay::testing::drive_log(g));
  const std::string d = dir.path().string();
  CliRun r = run("from-log " + d + "/drive.log --out " + d + "/map --res 10cm", dir, MAPTOOLS_EXE);
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_NE(r.out.find("60 scans"), std::string::npos) << r.out;
  const GridFile f = read_grid_file(dir / "map" / "grid.h5");
  EXPECT_TRUE(std::filesystem::exists(dir / "map" / "preview.png"));
  const auto& G = f.grid.geometry();
  EXPECT_NEAR(G.resolution_m(), 0.1, 1e-12);
  auto at = [&](Vec2 p) { return f.grid.at(G.cell_of(p)); };
  // small_room: origin (2, -1), 70 x 50 cells at 10 cm with a border wall; the robot starts
  // at (3, 0) heading +x.
  EXPECT_EQ(at({3.5, 0.0}), Cell::Free);
  EXPECT_EQ(at({8.95, 0.0}), Cell::Occupied);  // the east wall
  EXPECT_EQ(f.provenance.generator.rfind("map-tools from-log", 0), 0u);
  r = run("from-log " + d + "/missing.log --out " + d + "/m2", dir, MAPTOOLS_EXE);
  EXPECT_EQ(r.code, 1);
}
#endif

}  // namespace
}  // namespace floorcast
