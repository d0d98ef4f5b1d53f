// The `floorcast` command end to end: it is run as a process, as a user runs it.
#include <gtest/gtest.h>
#include <sys/wait.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "floorcast/artifacts/occupancy_grid.hpp"
#include "floorcast/logs/log.hpp"
#include "floorcast/logs/track.hpp"
#include "floorcast/mcl/config.hpp"
#include "floorcast/replay_testing/synthetic_log.hpp"
#include "floorcast/replay_testing/table_file.hpp"
#include "floorcast/testing/testing.hpp"

namespace floorcast {
namespace {

using CliRun = testing::CommandResult;

CliRun run(const std::string& args, const floorcast::testing::TempDir& dir,
           const std::string& exe = FLOORCAST_EXE) {
  return testing::run_command(exe, args, dir);
}

TEST(FloorcastCli, PrintConfigShowsEffectiveValuesThatParseBack) {
  floorcast::testing::TempDir dir;
  const CliRun r =
      run("replay --print-config --set particles.count=800 --set sensor.mount_yaw_deg=90", dir);
  ASSERT_EQ(r.code, 0) << r.err;
  const mcl::MclConfig c = mcl::parse_config_yaml(r.out, "printed");
  EXPECT_EQ(c.particles.count, 800);
  EXPECT_NEAR(c.sensor.mount_yaw_rad, M_PI / 2, 1e-9);
}

TEST(FloorcastCli, ErrorsAreOneLineAndExitOne) {
  floorcast::testing::TempDir dir;
  CliRun r = run("replay --rays " + (dir / "missing.h5").string() + " --log x --out " +
                     (dir / "t.csv").string(),
                 dir);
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
  // A track that never comes near the reference has nothing to score: no error figures (zeros
  // would read as a perfect run) and a non-zero exit.
  {
    std::vector<logs::TrackRow> far = track;
    for (auto& row : far) row.pose = {40, 40, 0};
    std::ofstream out(dir / "far.csv");
    logs::write_track(out, far);
  }
  r = run("eval " + d + "/far.csv --reference " + d + "/drive.log", dir);
  EXPECT_EQ(r.code, 1) << r.out;
  EXPECT_NE(r.out.find("converged: no"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("position_rmse_m: n/a"), std::string::npos) << r.out;
  EXPECT_NE(r.err.find("never converged"), std::string::npos) << r.err;
  r = run("calibrate-sensor --rays " + d + "/rays.h5 --log " + d + "/drive.log --out " + d +
              "/calib.yaml",
          dir);
  ASSERT_EQ(r.code, 0) << r.err;
  const mcl::MclConfig c = mcl::load_config_file(d + "/calib.yaml");
  EXPECT_NO_THROW(c.validate());
  EXPECT_GT(c.sensor.z_hit, 0.5);
}

// A deployed bundle: verify-bundle accepts it intact, and both verify-bundle and replay --bundle
// refuse it once its table was tampered with.
TEST(FloorcastCli, RefusesATamperedBundle) {
  floorcast::testing::TempDir dir;
  const auto b = dir / "bundle";
  for (const char* sub : {"bin", "data", "floors/00"}) std::filesystem::create_directories(b / sub);
  const auto g = replay::testing::small_room();
  const mcl::testing::InMemoryTable t(g, 360, 12.0, 0.001);
  const artifacts::OccupancyGrid grid = g.occupancy();
  artifacts::write_grid_file(b / "floors/00/grid.h5", grid, {"test", "", "test", 0});
  replay::testing::write_table_file(b / "floors/00/rays.h5", t, grid.content_sha256());
  std::filesystem::copy_file(FLOORCAST_EXE, b / "bin/floorcast");
  floorcast::testing::write_text(b / "data/building.yaml", "format_version: 1\n");
  floorcast::testing::write_text(b / "BUNDLE.txt", "test bundle\n");
  logs::write_floorcast_log_file(dir / "drive.log", replay::testing::drive_log(g));
  const std::string bd = b.string(), d = dir.path().string();
  const std::string manifest = "cd " + bd +
                               " && find . -type f ! -name MANIFEST.sha256 | sed 's|^./||' | "
                               "sort | xargs sha256sum > MANIFEST.sha256";
  ASSERT_EQ(std::system(manifest.c_str()), 0);
  CliRun r = run("verify-bundle " + bd, dir);
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_NE(r.out.find("OK (5 files"), std::string::npos) << r.out;
  const std::string replay = "replay --bundle " + bd + " --rays floors/00/rays.h5 --log " + d +
                             "/drive.log --out " + d + "/track.csv --max-scans 3";
  r = run(replay, dir);
  ASSERT_EQ(r.code, 0) << r.err;
  // A table cast from another grid, in a manifest that matches (issue 16: it passed).
  replay::testing::write_table_file(b / "floors/00/rays.h5", t, std::string(64, 'e'));
  ASSERT_EQ(std::system(manifest.c_str()), 0);
  r = run("verify-bundle " + bd, dir);
  EXPECT_EQ(r.code, 1);
  EXPECT_NE(r.err.find("floors/00/rays.h5 does not belong to floors/00/grid.h5"), std::string::npos)
      << r.err;
  r = run(replay, dir);
  EXPECT_EQ(r.code, 1);
  EXPECT_NE(r.err.find("was cast from grid eeeeeeeeeeee"), std::string::npos) << r.err;
  replay::testing::write_table_file(b / "floors/00/rays.h5", t, grid.content_sha256());
  ASSERT_EQ(std::system(manifest.c_str()), 0);
  {
    std::fstream f(b / "floors/00/rays.h5", std::ios::in | std::ios::out | std::ios::binary);
    f.seekp(-10, std::ios::end);
    f.put('X');
  }
  r = run("verify-bundle " + bd, dir);
  EXPECT_EQ(r.code, 1);
  EXPECT_NE(r.err.find("floors/00/rays.h5 does not match MANIFEST.sha256"), std::string::npos)
      << r.err;
  EXPECT_EQ(run("verify-bundle --quick " + bd, dir).code, 0);  // names and kinds are intact
  r = run(replay, dir);
  EXPECT_EQ(r.code, 1);
  EXPECT_NE(r.err.find("does not match MANIFEST.sha256"), std::string::npos) << r.err;
}

}  // namespace
}  // namespace floorcast
