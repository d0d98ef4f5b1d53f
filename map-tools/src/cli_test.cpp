// map-tools' command line in-process (floorcast::maptools::run_cli); jobs_test.cpp runs the
// built executable.
#include "floorcast/maptools/cli.hpp"

#include <gtest/gtest.h>

#include <sstream>
#include <vector>

#include "cli_util.hpp"
#include "floorcast/artifacts/occupancy_grid.hpp"
#include "floorcast/core/error.hpp"
#include "floorcast/core/file_io.hpp"
#include "floorcast/testing/testing.hpp"

namespace floorcast::maptools {
namespace {

using floorcast::testing::TempDir;
using floorcast::testing::write_text;

struct CliResult {
  int code;
  std::string out, err;
};

CliResult run(std::vector<std::string> args) {
  args.insert(args.begin(), "map-tools");
  std::vector<const char*> argv;
  for (const auto& a : args) argv.push_back(a.c_str());
  std::ostringstream out, err;
  const int code = run_cli(int(argv.size()), argv.data(), out, err);
  return {code, out.str(), err.str()};
}

// A square room of 4 x 4 m walked around: FLASER scans of 180 beams from three poses.
std::string room_log() {
  std::ostringstream s;
  const double poses[3][2] = {{1.5, 1.5}, {2.0, 2.0}, {2.5, 2.0}};
  for (const auto& p : poses) {
    s << "FLASER 180";
    for (int i = 0; i < 180; ++i) s << " 1.2";
    s << " " << p[0] << " " << p[1] << " 0 " << p[0] << " " << p[1] << " 0 10.0 host 10.0\n";
  }
  return s.str();
}

TEST(MapToolsRunCli, HelpVersionAndUsageErrors) {
  const CliResult help = run({"--help"});
  EXPECT_EQ(help.code, 0);
  for (const char* sub : {"grid", "polygons", "fit", "info", "from-log"})
    EXPECT_NE(help.out.find(sub), std::string::npos) << sub;
  EXPECT_EQ(run({"--version"}).code, 0);
  const CliResult none = run({});
  EXPECT_NE(none.code, 0);
  EXPECT_FALSE(none.err.empty());
  const CliResult bad = run({"info", "/nonexistent/grid.h5"});
  EXPECT_EQ(bad.code, 1);
  EXPECT_EQ(bad.err.rfind("map-tools: ", 0), 0u) << bad.err;
}

TEST(MapToolsRunCli, FromLogWritesWhatGridWrites) {
  TempDir dir;
  write_text(dir / "room.log", room_log());
  const CliResult r = run({"from-log", (dir / "room.log").string(), "--out", (dir / "out").string(),
                           "--res", "10cm", "--mount", "0.1, 0, 0", "--module", "7"});
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_EQ(r.out.rfind("from-log: 3 scans, 540 beams -> ", 0), 0u) << r.out;
  for (const char* f : {"grid.h5", "grid.pgm", "grid.yaml", "preview.png"})
    EXPECT_TRUE(std::filesystem::exists(dir / "out" / f)) << f;
  const artifacts::GridFile g = artifacts::read_grid_file(dir / "out" / "grid.h5");
  EXPECT_EQ(g.provenance.module, 7);
  EXPECT_DOUBLE_EQ(g.grid.geometry().resolution_m(), 0.1);
  EXPECT_GT(g.grid.count(artifacts::Cell::Free), 0u);
  EXPECT_GT(g.grid.count(artifacts::Cell::Occupied), 0u);

  const CliResult mount = run({"from-log", (dir / "room.log").string(), "--out",
                               (dir / "bad").string(), "--mount", "0.1,0"});
  EXPECT_EQ(mount.code, 1);
  EXPECT_NE(mount.err.find("--mount"), std::string::npos) << mount.err;
  EXPECT_FALSE(std::filesystem::exists(dir / "bad" / "grid.h5"));

  // Issue 14, one unit convention: the mount takes units; a bare yaw is radians, and -20 (meant
  // as degrees) is refused naming the slip.
  const CliResult units =
      run({"from-log", (dir / "room.log").string(), "--out", (dir / "units").string(), "--res",
           "100mm", "--mount", "10cm, 0mm, 0deg"});
  ASSERT_EQ(units.code, 0) << units.err;
  EXPECT_EQ(core::read_file(dir / "units" / "grid.pgm"), core::read_file(dir / "out" / "grid.pgm"));
  const CliResult slip = run({"from-log", (dir / "room.log").string(), "--out",
                              (dir / "bad").string(), "--mount", "0.1,0,-20"});
  EXPECT_EQ(slip.code, 1);
  EXPECT_NE(slip.err.find("--mount theta: -20 rad is outside the plausible heading range"),
            std::string::npos)
      << slip.err;
  EXPECT_NE(slip.err.find("write -20deg"), std::string::npos) << slip.err;
  const CliResult wrong = run(
      {"from-log", (dir / "room.log").string(), "--out", (dir / "bad").string(), "--res", "5deg"});
  EXPECT_EQ(wrong.code, 1);
  EXPECT_NE(wrong.err.find("--res: unknown length unit 'deg'"), std::string::npos) << wrong.err;
}

TEST(MapToolsRunCli, FitHasItsOwnCommand) {
  TempDir dir;
  write_text(dir / "walls.csv",
             "polyline,x,y\nroom,0,0\nroom,4000,0\nroom,4000,3000\nroom,0,3000\n");
  const CliResult r = run({"fit", (dir / "walls.csv").string(), "--units", "mm", "--out",
                           (dir / "fitted.csv").string()});
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_EQ(r.out.rfind("map-tools fit: walls.csv 1 polylines", 0), 0u) << r.out;
  EXPECT_NE(core::read_file(dir / "fitted.csv", 1 << 20).find("4"), std::string::npos);
}

TEST(MapToolsRunCli, LibraryExceptionsAreNamedWithCommandAndInput) {
  auto message = [](auto thrower) {
    try {
      cli::guarded("grid", {"plan.png", "", "building.yaml"}, thrower);
    } catch (const core::Error& e) {
      return std::string(e.what());
    }
    return std::string();
  };
  const std::string cv_msg = message([] {
    throw cv::Exception(cv::Error::StsNoMem, "Failed to allocate", "dilate", "morph.cpp", 1);
  });
  EXPECT_NE(cv_msg.find("grid plan.png, building.yaml: image processing failed in dilate"),
            std::string::npos)
      << cv_msg;
  const std::string mem = message([] { throw std::bad_alloc(); });
  EXPECT_NE(mem.find("grid plan.png, building.yaml: out of memory"), std::string::npos) << mem;
  EXPECT_EQ(message([] {}), "");
}

}  // namespace
}  // namespace floorcast::maptools
