// The `floorcast` command end to end: it is run as a process, as a user runs it.
#include <gtest/gtest.h>
#include <sys/wait.h>
#include <zlib.h>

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
  // What the data said (issue 14): the mount, the share of readings agreeing with the table.
  EXPECT_NE(r.err.find("LIDAR mount: the log's scans carry no robot pose"), std::string::npos)
      << r.err;
  EXPECT_NE(r.err.find("readings of the first 50 scans agree with the table"), std::string::npos)
      << r.err;
  EXPECT_EQ(r.err.find("warning"), std::string::npos) << r.err;
  {
    const CliRun p =
        run("replay --print-config --rays " + d + "/rays.h5 --log " + d + "/drive.log", dir);
    ASSERT_EQ(p.code, 0) << p.err;
    EXPECT_NE(p.out.find("# sensor.max_range_m: from the table"), std::string::npos) << p.out;
    EXPECT_NE(p.out.find("# beam bearings: from the log's scans: 60 scans of 360 readings"),
              std::string::npos)
        << p.out;
    EXPECT_NO_THROW(mcl::parse_config_yaml(p.out, "printed"));
  }
  r = run("eval " + d + "/track.csv --reference " + d + "/drive.log", dir);
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_NE(r.out.find("converged: yes"), std::string::npos) << r.out;
  const auto after = r.out.find("after_first_10pct_position_rmse_m: ");
  ASSERT_NE(after, std::string::npos) << r.out;
  EXPECT_LT(std::stod(r.out.substr(after + 35)), 0.05) << r.out;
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
  // After the first 10 % the far rows are scored: 57 m off, not n/a.
  const auto far_after = r.out.find("after_first_10pct_position_rmse_m: ");
  ASSERT_NE(far_after, std::string::npos) << r.out;
  EXPECT_GT(std::stod(r.out.substr(far_after + 35)), 30.0) << r.out;
  r = run("calibrate-sensor --rays " + d + "/rays.h5 --log " + d + "/drive.log --out " + d +
              "/calib.yaml",
          dir);
  ASSERT_EQ(r.code, 0) << r.err;
  const mcl::MclConfig c = mcl::load_config_file(d + "/calib.yaml");
  EXPECT_NO_THROW(c.validate());
  EXPECT_GT(c.sensor.z_hit, 0.5);
}

// Issue 16, the localization commands: every hostile input or option is refused with exit 1, a
// message naming the file, line, option or range, and no output left behind.
class HostileInputs : public ::testing::Test {
 protected:
  void SetUp() override {
    const auto g = replay::testing::small_room();
    const mcl::testing::InMemoryTable t(g, 360, 12.0, 0.001);
    replay::testing::write_table_file(dir / "rays.h5", t);
    logs::write_floorcast_log_file(dir / "drive.log", replay::testing::drive_log(g));
    d = dir.path().string();
  }
  // `replay` on the small room with `extra` options, expecting a refusal mentioning `want`.
  void refused(const std::string& args, const std::string& want) {
    const CliRun r = run(args, dir);
    EXPECT_EQ(r.code, 1) << args << "\n" << r.err;
    EXPECT_NE(r.err.find(want), std::string::npos) << args << "\n" << r.err;
    EXPECT_EQ(r.err.rfind("floorcast: ", 0), 0u) << r.err;
    EXPECT_FALSE(std::filesystem::exists(dir / "track.csv")) << args;
  }
  std::string replay(const std::string& extra, const std::string& log = "drive.log") {
    return "replay --rays " + d + "/rays.h5 --log " + d + "/" + log + " --out " + d +
           "/track.csv " + extra;
  }
  floorcast::testing::TempDir dir;
  std::string d;
};

TEST_F(HostileInputs, OutputNamingAnInputIsRefusedAndTheInputKept) {
  const std::string before = floorcast::testing::read_text(dir / "drive.log");
  CliRun r = run(
      "replay --rays " + d + "/rays.h5 --log " + d + "/drive.log --out " + d + "/drive.log", dir);
  EXPECT_EQ(r.code, 1);
  EXPECT_NE(r.err.find("--out"), std::string::npos) << r.err;
  std::filesystem::create_symlink(dir / "rays.h5", dir / "link.h5");
  r = run("replay --rays " + d + "/rays.h5 --log " + d + "/drive.log --out " + d + "/link.h5", dir);
  EXPECT_EQ(r.code, 1) << r.err;
  r = run("calibrate-sensor --rays " + d + "/rays.h5 --log " + d + "/drive.log --out " + d +
              "/./drive.log",
          dir);
  EXPECT_EQ(r.code, 1);
  EXPECT_NE(r.err.find("--out"), std::string::npos) << r.err;
  EXPECT_EQ(floorcast::testing::read_text(dir / "drive.log"), before);
}

TEST_F(HostileInputs, ValuesOutsideTheirRangeAreRefusedWithTheRange) {
  refused(replay("--odometry reference --odometry-noise=-0.02,0.002,0.01,0.001"),
          "--odometry-noise alpha1: -0.02 is outside the plausible motion noise coefficient range");
  refused(replay("--initial-sigma=-0.1,0.1,3"),
          "--initial-sigma x: -0.1 m is outside the plausible length range 0 or 0.0001 .. 1000 m");
  refused(replay("--initial-sigma 0.1,0.1,-3deg"), "--initial-sigma theta");
  refused(replay("--set particles.kld_bin_xy_m=0"),
          "particles.kld_bin_xy_m: 0 m is outside the plausible cell size range 0.001 .. 10 m");
  refused(replay("--set sensor.max_range_m=1e308"), "sensor.max_range_m: 1e+308 m is outside");
  refused(replay("--initial 1e6,-1e6,0"),
          "the start pose (1000000, -1000000, 0) (--initial) is outside the map: the ray table "
          "covers x 2 .. 9 m, y -1 .. 4 m");
  refused(replay("--initial 2.05,-0.95,0"), "that the table did not cast");  // the wall
  refused(replay("--max-log-mib 0"), "--max-log-mib 0: expected 1 .. 65536");
  // A negative seed wrapped to 2^64 - 1 without a word.
  refused(replay("--odometry reference --odometry-seed -1"), "--odometry-seed");
  // The same run with sane values works.
  const CliRun ok = run(replay("--initial 3,0,0 --max-scans 5"), dir);
  EXPECT_EQ(ok.code, 0) << ok.err;
}

// Issue 14: one unit convention (docs/conventions.md): lengths and angles may carry a unit, a
// bare number is in metres or radians, and a value implausible in that unit names the slip.
TEST_F(HostileInputs, LengthsAndAnglesTakeUnitsAndBareNumbersAreMetresAndRadians) {
  CliRun ok =
      run(replay("--initial 300cm,0mm,0deg --initial-sigma 10cm,0.1m,3deg --max-scans 5"), dir);
  ASSERT_EQ(ok.code, 0) << ok.err;
  const auto a = logs::read_track_file(dir / "track.csv");
  std::filesystem::remove(dir / "track.csv");
  ok = run(replay("--initial 3,0,0 --initial-sigma 0.1,0.1,0.05236 --max-scans 5"), dir);
  ASSERT_EQ(ok.code, 0) << ok.err;
  const auto b = logs::read_track_file(dir / "track.csv");
  std::filesystem::remove(dir / "track.csv");
  ASSERT_EQ(a.size(), b.size());
  EXPECT_NEAR(a.front().pose.x, b.front().pose.x, 0.02);
  refused(replay("--initial 3,0,-20"),
          "--initial theta: -20 rad is outside the plausible heading range -6.283185307 .. "
          "6.283185307 rad (was it given in degrees? write -20deg");
  refused(replay("--initial-sigma 0.1,0.1,10"), "(was it given in degrees? write 10deg");
  refused(replay("--initial-sigma 5000,0.1,0.05"),
          "--initial-sigma x: 5000 m is outside the plausible length range");
  refused(replay("--initial 3m,0,90cm"), "--initial theta: unknown angle unit 'cm'");
  refused(replay("--initial 3deg,0,0"), "--initial x: unknown length unit 'deg'");
}

// Issue 14: replay --png draws the run, --covariance adds the optional track columns (which eval
// reads as it reads the short form), and a global run says when and where it converged.
TEST_F(HostileInputs, ReplayDrawsThePictureAndReportsConvergence) {
  const CliRun r = run(replay("--global --set particles.count=3000 --set gating.min_distance_m=0 "
                              "--covariance --png " +
                              d + "/run.png --snapshots 0,20"),
                       dir);
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_NE(r.err.find("floorcast replay: converged at scan "), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("from the reference"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("floorcast replay: peak RSS "), std::string::npos) << r.err;
  const std::string png = floorcast::testing::read_text(dir / "run.png");
  ASSERT_GT(png.size(), 8u);
  EXPECT_EQ(png.substr(1, 3), "PNG");
  const std::string text = floorcast::testing::read_text(dir / "track.csv");
  EXPECT_EQ(text.rfind("t,x,y,theta,cov_xx,cov_xy,cov_yy,cov_thth,lost\n", 0), 0u) << text;
  const auto track = logs::read_track_file(dir / "track.csv");
  ASSERT_EQ(track.size(), 60u);
  ASSERT_TRUE(track.back().health);
  EXPECT_GT(track.back().health->cov_xx, 0.0);
  EXPECT_LT(track.back().health->cov_xx, 0.05);
  const CliRun e = run("eval " + d + "/track.csv --reference " + d + "/drive.log", dir);
  EXPECT_EQ(e.code, 0) << e.err;
  EXPECT_NE(e.out.find("converged: yes"), std::string::npos) << e.out;
  // Snapshots are drawn into the picture, so they need --png, and name scans of the run.
  std::filesystem::remove(dir / "track.csv");
  refused(replay("--snapshots 3"), "--snapshots draws into --png");
  refused(replay("--png " + d + "/x.png --snapshots 500"), "snapshot scan 500 is outside");
  refused(replay("--png " + d + "/x.jpg"), "expected a .png name");
}

TEST_F(HostileInputs, BadLogsAreRefusedNamingFileAndLine) {
  // A FLASER count smaller than the ranges present.
  {
    std::ofstream f(dir / "short.log");
    f << "FLASER 100";
    for (int i = 0; i < 180; ++i) f << " 1.5";
    f << " 3 0 0 3 0 0 10.0 host 10.0\n";
  }
  refused(replay("", "short.log"), d + "/short.log:1: FLASER: 191 fields, expected 111");
  // floorcast's own format going backwards in time.
  {
    std::ofstream f(dir / "back.log");
    f << "floorcast-log 1\nODOM 2 0 0 0 0 0\nODOM 1 0 0 0 0 0\n";
  }
  refused(replay("", "back.log"), d + "/back.log:3: ODOM: t = 1 s is earlier");
  // A gzip file inflating past the cap: 2 MiB of odometry lines in a few kilobytes.
  {
    const std::string line = "ODOM 0.5 0.25 -0.1 0.3 0.01 0 12.5 pippo 12.5\n";
    gzFile gz = gzopen((dir / "big.log.gz").c_str(), "wb9");
    ASSERT_TRUE(gz);
    for (std::size_t i = 0; i < (2u << 20) / line.size(); ++i)
      ASSERT_GT(gzwrite(gz, line.data(), unsigned(line.size())), 0);
    gzclose(gz);
  }
  ASSERT_LT(std::filesystem::file_size(dir / "big.log.gz"), 64u << 10);
  refused(replay("--max-log-mib 1", "big.log.gz"),
          d + "/big.log.gz: inflates to more than 1 MiB of text, the cap on a log's size");
  const CliRun r =
      run("eval " + d + "/drive.log --reference " + d + "/big.log.gz --max-log-mib 1", dir);
  EXPECT_EQ(r.code, 1);
}

// floorcast noisy-log, as scripts/peer-mrpt.sh runs it: the replay of its output with the log's
// odometry writes the same track.csv as the replay of its input with --odometry reference and
// the same noise and seed (the printed decimals equal), and bad options are refused by name.
TEST_F(HostileInputs, NoisyLogReplaysAsTheReferenceOdometryReplay) {
  floorcast::testing::write_text(dir / "carmen.log", replay::testing::drive_carmen_text(
                                                         logs::read_log_file(dir / "drive.log")));
  const std::string noise = " --odometry-noise 0.03,0.002,0.01,0.001 --odometry-seed 5";
  CliRun r = run("noisy-log --log " + d + "/carmen.log --out " + d + "/noisy.log" + noise, dir);
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_NE(r.err.find("60 of "), std::string::npos) << r.err;
  r = run("replay --rays " + d + "/rays.h5 --log " + d + "/carmen.log --out " + d +
              "/reference.csv --odometry reference" + noise,
          dir);
  ASSERT_EQ(r.code, 0) << r.err;
  r = run("replay --rays " + d + "/rays.h5 --log " + d + "/noisy.log --out " + d + "/log.csv", dir);
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_EQ(floorcast::testing::read_text(dir / "log.csv"),
            floorcast::testing::read_text(dir / "reference.csv"));
  // Another seed: another track (the comparison can fail).
  r = run("replay --rays " + d + "/rays.h5 --log " + d + "/carmen.log --out " + d +
              "/other.csv --odometry reference --odometry-seed 6",
          dir);
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_NE(floorcast::testing::read_text(dir / "other.csv"),
            floorcast::testing::read_text(dir / "log.csv"));

  const auto refused_here = [&](const std::string& args, const std::string& want) {
    const CliRun bad = run("noisy-log " + args, dir);
    EXPECT_NE(bad.code, 0) << args << bad.err;
    EXPECT_NE(bad.err.find(want), std::string::npos) << args << "\n" << bad.err;
  };
  refused_here("--log " + d + "/carmen.log --out " + d + "/carmen.log", "would destroy the input");
  refused_here("--log " + d + "/carmen.log --out " + d + "/x.log --odometry-noise 0.1,0.1",
               "--odometry-noise");
  refused_here("--log " + d + "/carmen.log --out " + d + "/x.log --odometry-noise -1,0,0,0",
               "noisy-log: --odometry-noise alpha1");
  refused_here("--log " + d + "/drive.log --out " + d + "/x.log", "is a floorcast log");
  refused_here("--out " + d + "/x.log", "--log is required");
  refused_here("--log " + d + "/carmen.log --out " + d + "/x.log --odometry-seed -1",
               "--odometry-seed");
  EXPECT_FALSE(std::filesystem::exists(dir / "x.log"));
}

// A CARMEN log whose stamps all repeat (as the CSAIL log's) replays, with one note that says so.
TEST_F(HostileInputs, RepeatedCarmenStampsAreReportedOnce) {
  const logs::Log drive = logs::read_log_file(dir / "drive.log");
  {
    std::ofstream f(dir / "same.log");
    f << "\xEF\xBB\xBF# a CARMEN log with a byte-order mark and one stamp for every scan\n";
    for (const auto& s : drive.scans) {
      replay::testing::write_flaser_fields(f, s);
      f << " 1.13486e+09 host 1.13486e+09\n";
    }
  }
  const CliRun r = run(replay("--max-scans 10", "same.log"), dir);
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_NE(r.err.find("floorcast replay: note: " + d +
                       "/same.log: 59 of 60 scans repeat the previous stamp (line 3, 4, 5, 6, 7, "
                       "...)"),
            std::string::npos)
      << r.err;
  EXPECT_EQ(r.err.find("note:"), r.err.rfind("note:")) << r.err;  // once
}

TEST_F(HostileInputs, EvalWithNothingToScoreOrBadOptionsExitsNonZero) {
  ASSERT_EQ(run(replay(""), dir).code, 0);
  const std::string ref = " --reference " + d + "/drive.log";
  floorcast::testing::write_text(dir / "empty.csv", "t,x,y,theta\n");
  CliRun r = run("eval " + d + "/empty.csv" + ref, dir);
  EXPECT_EQ(r.code, 1);
  EXPECT_NE(r.out.find("position_rmse_m: n/a"), std::string::npos) << r.out;
  EXPECT_NE(r.err.find("has no rows, only its header"), std::string::npos) << r.err;
  // No row near the reference in time.
  {
    auto track = logs::read_track_file(dir / "track.csv");
    for (auto& row : track) row.stamp += std::chrono::hours(1);
    logs::write_track_file(dir / "late.csv", track);
  }
  r = run("eval " + d + "/late.csv" + ref, dir);
  EXPECT_EQ(r.code, 1);
  EXPECT_NE(r.out.find("position_rmse_m: n/a"), std::string::npos) << r.out;
  EXPECT_NE(r.err.find("no track row matches a reference row within 0.05 s"), std::string::npos)
      << r.err;
  for (const char* bad :
       {"--max-dt=-1", "--max-dt nan", "--max-dt inf", "--converged-hold 0",
        "--converged-position=-1", "--converged-heading 0", "--lost-position nan"}) {
    r = run("eval " + d + "/track.csv" + ref + " " + bad, dir);
    EXPECT_EQ(r.code, 1) << bad;
    EXPECT_NE(r.err.find("eval: --"), std::string::npos) << bad << ": " << r.err;
    EXPECT_EQ(r.out, "") << bad;
  }
  // A track saved with a byte-order mark is read.
  floorcast::testing::write_text(dir / "bom.csv",
                                 "\xEF\xBB\xBF" + floorcast::testing::read_text(dir / "track.csv"));
  r = run("eval " + d + "/bom.csv" + ref, dir);
  EXPECT_EQ(r.code, 0) << r.err;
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
