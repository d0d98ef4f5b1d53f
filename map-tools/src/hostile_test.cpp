// Hostile inputs (issue 16) through the built executable: every refusal exits 1 with one message
// naming the input and the option, and leaves no output (nor a temporary) behind.
#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cstdio>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "floorcast/testing/testing.hpp"

namespace floorcast::maptools {
namespace {

using floorcast::testing::TempDir;
using floorcast::testing::write_text;
namespace fs = std::filesystem;

struct CliRun {
  int status;
  std::string out;
};

CliRun run(const std::string& args) {
  const std::string cmd = std::string(FLOORCAST_MAPTOOLS_EXE) + " " + args + " 2>&1";
  FILE* p = popen(cmd.c_str(), "r");
  std::string out;
  std::array<char, 4096> buf{};
  while (std::size_t n = fread(buf.data(), 1, buf.size(), p)) out.append(buf.data(), n);
  const int status = pclose(p);
  return {WEXITSTATUS(status), out};
}

// Files in `dir` (none when it does not exist).
std::vector<std::string> files_in(const fs::path& dir) {
  std::vector<std::string> out;
  if (!fs::exists(dir)) return out;
  for (const auto& e : fs::directory_iterator(dir)) out.push_back(e.path().filename().string());
  return out;
}

class Hostile : public ::testing::Test {
 protected:
  void SetUp() override {
    // A 4 x 3 m room at 1 cm per pixel, and the same room as a CSV.
    cv::Mat img(320, 420, CV_8UC1, cv::Scalar(255));
    cv::rectangle(img, cv::Point(10, 10), cv::Point(409, 309), cv::Scalar(0), 2);
    ASSERT_TRUE(cv::imwrite(plan().string(), img));
    write_text(walls(), "x,y\n0,0\n4,0\n4,3\n0,3\n");
  }
  fs::path plan() const { return dir / "plan.png"; }
  fs::path walls() const { return dir / "walls.csv"; }

  // Runs `args --out DIR/out`, expects exit 1, every needle in the message, and no file written.
  void refuse(const std::string& args, const std::vector<std::string>& needles) {
    const fs::path out = dir / "out";
    fs::remove_all(out);
    const CliRun r = run(args + " --out " + out.string());
    EXPECT_EQ(r.status, 1) << args << "\n" << r.out;
    EXPECT_EQ(r.out.rfind("map-tools: ", 0), 0u) << r.out;
    EXPECT_EQ(std::count(r.out.begin(), r.out.end(), '\n'), 1) << r.out;
    for (const std::string& n : needles) EXPECT_NE(r.out.find(n), std::string::npos) << r.out;
    EXPECT_TRUE(files_in(out).empty()) << args << ": left " << files_in(out).size() << " files";
  }
  TempDir dir;
};

TEST_F(Hostile, ErosionLeavingNothingIsRefusedNotACrash) {
  refuse("polygons " + walls().string() + " --erode 1.5",
         {"walls.csv: erosion radius 1.5 m leaves no free space", "3.00 m wide", "below 1.50 m"});
  refuse("polygons " + walls().string() + " --erode 20", {"erosion radius", "20 m"});
}

TEST_F(Hostile, LengthOptionsOfGridAreBounded) {
  const std::string g = "grid --pixel-size 0.01 " + plan().string();
  refuse(g + " --gap-close 100", {"--gap-close", "100 m", "0.0001 .. 1 m"});
  refuse(g + " --gap-close 1e9", {"--gap-close", "1000000000 m"});
  refuse(g + " --speck 1e9", {"--speck", "1000000000 m"});
  refuse(g + " --speck 5", {"--speck", "5 m"});
  refuse(g + " --res 1000", {"--res", "1000 m", "cell size"});
  refuse(g + " --res 1e-40", {"--res", "cell size"});
  refuse("grid " + plan().string() + " --pixel-size 1e-300", {"--pixel-size"});
  refuse(g + " --origin 1e20,0", {"--origin", "1e+20 m"});
  refuse(g + " --seed 0,1e9", {"--seed"});
  // Relative to the print: a 4 m room at --res 10 is one cell, none of it free.
  refuse(g + " --res 10", {"plan.png: the grid has no free cell", "at 10 m"});
}

TEST_F(Hostile, ClosingDiscOrSpeckLargerThanThePrintIsRefused) {
  // A 60 x 60 px print (0.6 m): a 0.9 m gap needs a 91 px disc.
  cv::Mat small(60, 60, CV_8UC1, cv::Scalar(255));
  cv::rectangle(small, cv::Point(5, 5), cv::Point(54, 54), cv::Scalar(0), 1);
  ASSERT_TRUE(cv::imwrite((dir / "small.png").string(), small));
  refuse("grid --pixel-size 0.01 " + (dir / "small.png").string() + " --gap-close 0.9",
         {"small.png: --gap-close 0.9 m needs a closing disc of 91 px", "60 x 60 px"});
  refuse("grid --pixel-size 0.01 " + (dir / "small.png").string() + " --speck 0.9",
         {"small.png: --speck 0.9 m (90 px) is larger than the whole print"});
  // Only dots of 5 px: a 10 cm speck size removes all of the drawing.
  cv::Mat dots(300, 300, CV_8UC1, cv::Scalar(255));
  for (int k = 0; k < 5; ++k)
    cv::rectangle(dots, cv::Point(40 + 50 * k, 100), cv::Point(44 + 50 * k, 104), cv::Scalar(0),
                  cv::FILLED);
  ASSERT_TRUE(cv::imwrite((dir / "dots.png").string(), dots));
  refuse("grid --pixel-size 0.01 " + (dir / "dots.png").string() + " --speck 0.1",
         {"dots.png: --speck 0.1 m removes all of the drawing (5 ink components"});
}

TEST_F(Hostile, ImplausibleRosYamlAndFromLogOptionsAreRefused) {
  ASSERT_TRUE(cv::imwrite((dir / "m.pgm").string(), cv::Mat(20, 20, CV_8UC1, cv::Scalar(254))));
  for (const char* r : {"1e-40", "1e-300"}) {
    write_text(dir / "m.yaml", std::string("image: m.pgm\nresolution: ") + r +
                                   "\norigin: [0, 0, 0]\nnegate: 0\noccupied_thresh: 0.65\n"
                                   "free_thresh: 0.196\n");
    refuse("grid --from-ros " + (dir / "m.yaml").string(), {"m.yaml: resolution", "cell size"});
  }
  write_text(dir / "log.txt", "FLASER 3 1 1 1 1 1 0 1 1 0 1.0 host 1.0\n");
  refuse("from-log " + (dir / "log.txt").string() + " --max-range -1", {"--max-range", "-1 m"});
  refuse("from-log " + (dir / "log.txt").string() + " --res 1e-40", {"from-log --res"});
}

TEST_F(Hostile, PolylineFilesAreBounded) {
  write_text(dir / "far.csv", "x,y\n0,0\n1e300,0\n3,4\n");
  refuse("polygons " + (dir / "far.csv").string(), {"far.csv:3: polyline 1 x: 1e+300 m"});
  write_text(dir / "bulge.csv", "polyline,x,y,bulge\nA,0,0,1e6\nA,3,0,0\nA,3,4,0\n");
  refuse("polygons " + (dir / "bulge.csv").string(),
         {"bulge.csv:2: field 'bulge'", "1000000 is outside", "-100 .. 100"});
  refuse("fit " + (dir / "bulge.csv").string(), {"bulge.csv:2"});
  // A byte-order mark is accepted.
  write_text(dir / "bom.csv", "\xEF\xBB\xBFx,y\n0,0\n4,0\n4,3\n0,3\n");
  const CliRun ok =
      run("polygons " + (dir / "bom.csv").string() + " --out " + (dir / "bom").string());
  EXPECT_EQ(ok.status, 0) << ok.out;
  // A duplicate key in building.yaml names both lines.
  write_text(dir / "building.yaml",
             "format_version: 1\nname: t\nrobot_radius_m: 0.17\nrobot_radius_m: 0.25\n"
             "modules:\n  - id: 0\n    plan: plan.png\n    walls: walls.csv\n");
  refuse("polygons --building " + (dir / "building.yaml").string() + " --module 0",
         {"building.yaml:4: duplicate key 'robot_radius_m' (first at line 3)"});
}

TEST_F(Hostile, OutputNamingAnInputIsRefused) {
  // fit: the output CSV is the input.
  const std::string before = "x,y\n0,0\n4,0\n4,3\n0,3\n";
  const CliRun fit = run("fit " + walls().string() + " --out " + walls().string());
  EXPECT_EQ(fit.status, 1);
  EXPECT_NE(fit.out.find("--out"), std::string::npos) << fit.out;
  EXPECT_EQ(floorcast::testing::read_text(walls()), before);
  // grid --from-ros DIR/grid.yaml --out DIR would overwrite the map it reads.
  const fs::path d = dir / "map";
  ASSERT_EQ(run("grid --pixel-size 0.01 " + plan().string() + " --out " + d.string()).status, 0);
  const CliRun ros = run("grid --from-ros " + (d / "grid.yaml").string() + " --out " + d.string());
  EXPECT_EQ(ros.status, 1);
  EXPECT_NE(ros.out.find("is the input"), std::string::npos) << ros.out;
  // polygons: a --grid named navmesh.h5 in the output directory (any input counts).
  const CliRun poly = run("polygons " + walls().string() + " --grid " + (d / "grid.h5").string() +
                          " --out " + d.string());
  EXPECT_EQ(poly.status, 0) << poly.out;  // reading DIR/grid.h5 and writing DIR/navmesh.h5 is fine
}

TEST_F(Hostile, GridOutputsAreCommittedTogetherOrNotAtAll) {
  // preview.png cannot be written (a directory of that name): no grid.h5, grid.pgm or grid.yaml
  // may appear without it, and no temporary is left.
  const fs::path out = dir / "set";
  fs::create_directories(out / "preview.png");
  const CliRun r = run("grid --pixel-size 0.01 " + plan().string() + " --out " + out.string());
  EXPECT_EQ(r.status, 1) << r.out;
  EXPECT_NE(r.out.find("preview.png"), std::string::npos) << r.out;
  const std::vector<std::string> left = files_in(out);
  EXPECT_EQ(left, std::vector<std::string>{"preview.png"}) << left.size();
}

}  // namespace
}  // namespace floorcast::maptools
