// `floorcast telemetry` and `floorcast score` run as a user runs them: files in, table and
// files out, one-line errors with the file, line and column and a non-zero exit.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>

#include "floorcast/artifacts/occupancy_grid.hpp"
#include "floorcast/testing/testing.hpp"

namespace {

namespace fs = std::filesystem;
using floorcast::testing::read_text;
using floorcast::testing::run_command;
using floorcast::testing::TempDir;
using floorcast::testing::write_text;

const std::string kExe = FLOORCAST_EXE;

TEST(TelemetryCommand, PrintsTheStagesAndTheRateAndDrawsThePlot) {
  TempDir tmp;
  std::string csv =
      "t,sensors_ms,lidar_ms,localization_ms,navigation_ms,total_ms,scan,updated,module\n";
  for (int i = 0; i < 100; ++i) {
    char row[128];
    std::snprintf(row, sizeof row, "%.4f,0.5,1.0,%d.0,0.5,%d.5,1,1,0\n", 0.2 * i, i % 10,
                  i % 10 + 2);
    csv += row;
  }
  write_text(tmp / "run.csv", csv);
  const auto r = run_command(
      kExe, "telemetry " + (tmp / "run.csv").string() + " --png " + (tmp / "cycle.png").string(),
      tmp);
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_NE(r.out.find("localization       4.000     8.000     9.000     9.000"), std::string::npos)
      << r.out;
  EXPECT_NE(r.out.find("5.00 Hz"), std::string::npos) << r.out;
  EXPECT_EQ(read_text(tmp / "cycle.png").substr(1, 3), "PNG");

  // --png naming the CSV it reads (here through a symbolic link) is refused; the CSV is kept.
  fs::create_symlink(tmp / "run.csv", tmp / "link.png");
  const auto over = run_command(
      kExe, "telemetry " + (tmp / "run.csv").string() + " --png " + (tmp / "link.png").string(),
      tmp);
  EXPECT_EQ(over.code, 1);
  EXPECT_NE(over.err.find("--png"), std::string::npos) << over.err;
  EXPECT_EQ(read_text(tmp / "run.csv"), csv);

  write_text(tmp / "bad.csv", csv + "20.0,0.5,1.0,x,0.5,2.5,1,1,0\n");
  const auto bad = run_command(kExe, "telemetry " + (tmp / "bad.csv").string(), tmp);
  EXPECT_EQ(bad.code, 1);
  EXPECT_NE(bad.err.find("bad.csv:102:14: localization_ms: expected a number, got 'x'"),
            std::string::npos)
      << bad.err;
}

TEST(ScoreCommand, WritesTheSummaryAndOnePicturePerModule) {
  TempDir tmp;
  // Floors for the two-room fixture building (modules 0 and 1): a free grid with a border.
  for (const char* nn : {"00", "01"}) {
    fs::create_directories(tmp.path() / "floors" / nn);
    floorcast::core::GridGeometry g(60, 100, 0.05);
    floorcast::artifacts::OccupancyGrid grid(g, floorcast::artifacts::Cell::Free);
    for (int c = 0; c < 100; ++c) grid.set({0, c}, floorcast::artifacts::Cell::Occupied);
    floorcast::artifacts::write_grid_file(tmp.path() / "floors" / nn / "grid.h5", grid, {});
  }
  std::string truth = "t,module,x,y,theta\n", est = truth;
  for (int i = 0; i <= 80; ++i) {
    char row[96];
    const double t = 0.05 * i;
    std::snprintf(row, sizeof row, "%.3f,%d,%.4f,1.5,0.0\n", t, t < 2.0 ? 0 : 1, 0.5 + 0.5 * t);
    truth += row;
    if (i % 2 == 0) {
      std::snprintf(row, sizeof row, "%.3f,%d,%.4f,1.52,0.01\n", t, t < 2.0 ? 0 : 1, 0.5 + 0.5 * t);
      est += row;
    }
  }
  write_text(tmp / "truth.csv", truth);
  write_text(tmp / "estimate.csv", est);
  write_text(tmp / "events.csv", "t,kind,detail\n0.0,start,\n4.0,arrived,1:2.5,1.5\n");
  write_text(tmp / "sim.csv", "t,kind,detail\n2.0,door,1\n");
  const std::string args =
      "score --truth " + (tmp / "truth.csv").string() + " --estimate " +
      (tmp / "estimate.csv").string() + " --events " + (tmp / "events.csv").string() +
      " --sim-events " + (tmp / "sim.csv").string() + " --floors " + (tmp / "floors").string() +
      " --building " + std::string(FLOORCAST_FIXTURE_BUILDING) + " --out " + (tmp / "out").string();
  const auto r = run_command(kExe, args, tmp);
  ASSERT_EQ(r.code, 0) << r.err;
  const auto json = read_text(tmp / "out" / "summary.json");
  for (const char* key : {"\"arrived\": true", "\"duration_s\": 4.000", "\"rmse_m\": 0.0200",
                          "\"max_error_m\": 0.0200", "\"bumps\": 0", "\"converged\": true",
                          "\"cycle_p99_ms\": null", "\"modules\": [0, 1]"})
    EXPECT_NE(json.find(key), std::string::npos) << key << "\n" << json;
  EXPECT_NE(r.out.find("rmse_m           0.0200"), std::string::npos) << r.out;
  EXPECT_EQ(read_text(tmp / "out" / "traj-00.png").substr(1, 3), "PNG");
  EXPECT_EQ(read_text(tmp / "out" / "traj-01.png").substr(1, 3), "PNG");

  // summary.json that is one of the inputs (a hard link to the truth) is refused, and kept.
  fs::create_directories(tmp.path() / "over");
  fs::create_hard_link(tmp / "truth.csv", tmp / "over" / "summary.json");
  std::string over_args = args;
  over_args.replace(over_args.rfind(" --out "), std::string::npos,
                    " --out " + (tmp / "over").string());
  const auto over = run_command(kExe, over_args, tmp);
  EXPECT_EQ(over.code, 1);
  EXPECT_NE(over.err.find("--out"), std::string::npos) << over.err;
  EXPECT_EQ(read_text(tmp / "truth.csv"), truth);

  write_text(tmp / "estimate.csv", est + "9.0,1,1.0,abc,0\n");
  const auto bad = run_command(kExe, args, tmp);
  EXPECT_EQ(bad.code, 1);
  EXPECT_NE(bad.err.find("estimate.csv:43:11: y: expected a number, got 'abc'"), std::string::npos)
      << bad.err;
  write_text(tmp / "estimate.csv", "t,module,x,y,theta\n0.1,7,1,1,0\n");
  const auto unknown = run_command(kExe, args, tmp);
  EXPECT_EQ(unknown.code, 1);
  EXPECT_NE(unknown.err.find("module 7"), std::string::npos) << unknown.err;
}

}  // namespace
