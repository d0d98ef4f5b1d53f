// End-to-end: the map-tools executable in both command forms `make floors` uses, its outputs,
// its summary line, and its refusals (exit 1, one message, nothing written).
#include "floorcast/maptools/jobs.hpp"

#include <gtest/gtest.h>

#include <array>
#include <cstdio>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "floorcast/artifacts/navmesh.hpp"
#include "floorcast/artifacts/occupancy_grid.hpp"
#include "floorcast/core/file_io.hpp"
#include "floorcast/core/sha256.hpp"
#include "floorcast/rosmap/ros_map.hpp"
#include "floorcast/testing/testing.hpp"

namespace floorcast::maptools {
namespace {

using floorcast::testing::TempDir;
using floorcast::testing::write_text;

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

// Module 3: a 4 x 3 m room (1 cm pixels) with a 20 cm pillar, as a print and as a keyed CSV.
void write_module(const TempDir& dir) {
  std::filesystem::create_directories(dir / "modules/03");
  cv::Mat img(320, 420, CV_8UC1, cv::Scalar(255));
  cv::rectangle(img, cv::Point(10, 10), cv::Point(409, 309), cv::Scalar(0), 1);    // 4 x 3 m
  cv::rectangle(img, cv::Point(150, 150), cv::Point(169, 169), cv::Scalar(0), 1);  // pillar outline
  ASSERT_TRUE(cv::imwrite((dir / "modules/03/plan.png").string(), img));
  // The same room in the map frame (origin at the drawing's lower-left corner), in mm.
  write_text(dir / "modules/03/walls.csv",
             "polyline,x,y\nroom,0,0\nroom,4000,0\nroom,4000,3000\nroom,0,3000\n"
             "p,1400,1400\np,1600,1400\np,1600,1600\np,1400,1600\n");
  write_text(dir / "building.yaml",
             "format_version: 1\nname: test\nrobot_radius_m: 0.17\nclearance_m: 0.03\n"
             "defaults:\n  pixel_size_m: 0.01\n  resolution_m: 0.05\n  csv_units: mm\n"
             "modules:\n  - id: 3\n    plan: modules/03/plan.png\n    walls: modules/03/walls.csv\n"
             "    seeds: [[1.0, 1.0]]\n  - id: 4\n    plan: modules/03/plan.png\n"
             "portals:\n  - id: d3-4\n    kind: door\n"
             "    from: {module: 3, segment: [[4.0, 1.0], [4.0, 2.0]]}\n"
             "    to: {module: 4, segment: [[0.0, 1.0], [0.0, 2.0]]}\n");
}

TEST(MapToolsCli, BuildingFormWritesEveryArtifact) {
  TempDir dir;
  write_module(dir);
  const auto out = dir / "floors/03";
  const CliRun g = run("grid --building " + (dir / "building.yaml").string() +
                       " --module 3 --out " + out.string());
  ASSERT_EQ(g.status, 0) << g.out;
  EXPECT_NE(g.out.find("80x60 cells @ 0.05 m"), std::string::npos) << g.out;
  EXPECT_NE(g.out.find("free "), std::string::npos);
  EXPECT_EQ(std::count(g.out.begin(), g.out.end(), '\n'), 1) << g.out;
  for (const char* f : {"grid.h5", "grid.pgm", "grid.yaml", "preview.png"})
    EXPECT_TRUE(std::filesystem::exists(out / f)) << f;
  const artifacts::GridFile grid = artifacts::read_grid_file(out / "grid.h5");
  EXPECT_EQ(grid.provenance.module, 3);
  EXPECT_EQ(grid.provenance.source_sha256, core::sha256_file(dir / "modules/03/plan.png"));
  EXPECT_NE(grid.provenance.generator.find("gap_close_m=0.05"), std::string::npos);
  EXPECT_EQ(grid.grid.at({0, 0}), artifacts::Cell::Occupied);
  EXPECT_EQ(grid.grid.at({20, 20}), artifacts::Cell::Free);
  // The ROS pair loads (map_server's rule) to the same cells.
  EXPECT_EQ(rosmap::to_occupancy_grid(rosmap::load_ros_map(out / "grid.yaml")), grid.grid);

  const CliRun p = run("polygons --building " + (dir / "building.yaml").string() +
                       " --module 3 --out " + out.string());
  ASSERT_EQ(p.status, 0) << p.out;
  EXPECT_NE(p.out.find("IoU"), std::string::npos) << p.out;
  const artifacts::NavMeshFile mesh = artifacts::read_navmesh_file(out / "navmesh.h5");
  EXPECT_EQ(mesh.mesh.module, 3);
  EXPECT_DOUBLE_EQ(mesh.mesh.robot_radius_m, 0.2);
  ASSERT_EQ(mesh.mesh.portals.size(), 1u);
  EXPECT_EQ(mesh.mesh.portals[0].target_module, 4);
  EXPECT_TRUE(std::filesystem::exists(out / "navmesh.png"));
  // Print and CSV agree: the IoU is printed with three decimals.
  const auto at = p.out.find("IoU ");
  EXPECT_GT(std::stod(p.out.substr(at + 4, 5)), 0.9) << p.out;

  const CliRun info = run("info " + (out / "grid.h5").string());
  EXPECT_EQ(info.status, 0) << info.out;
  EXPECT_NE(info.out.find("floorcast.grid"), std::string::npos) << info.out;
}

TEST(MapToolsCli, ExplicitFormAndRosImport) {
  TempDir dir;
  write_module(dir);
  const auto out = dir / "explicit";
  const CliRun g = run("grid " + (dir / "modules/03/plan.png").string() +
                       " --pixel-size 0.01 --res 0.05 --seed 1,1 --out " + out.string());
  ASSERT_EQ(g.status, 0) << g.out;
  const CliRun r =
      run("grid --from-ros " + (out / "grid.yaml").string() + " --out " + (dir / "ros").string());
  ASSERT_EQ(r.status, 0) << r.out;
  EXPECT_EQ(artifacts::read_grid_file(dir / "ros/grid.h5").grid,
            artifacts::read_grid_file(out / "grid.h5").grid);
  const CliRun p = run("polygons " + (dir / "modules/03/walls.csv").string() +
                       " --units mm --out " + out.string());
  ASSERT_EQ(p.status, 0) << p.out;
  const CliRun f = run("fit " + (dir / "modules/03/walls.csv").string() + " --units mm --out " +
                       (dir / "fit.csv").string());
  ASSERT_EQ(f.status, 0) << f.out;
  EXPECT_NE(floorcast::core::read_file(dir / "fit.csv").find("room,4,3"), std::string::npos);
}

TEST(MapToolsCli, BadInputExitsNonZeroAndWritesNothing) {
  TempDir dir;
  write_module(dir);
  auto refuse = [&](const std::string& args, const std::string& needle) {
    const auto out = dir / "bad";
    std::filesystem::remove_all(out);
    const CliRun r = run(args + " --out " + out.string());
    EXPECT_EQ(r.status, 1) << args << "\n" << r.out;
    EXPECT_NE(r.out.find("map-tools: "), std::string::npos) << r.out;
    EXPECT_NE(r.out.find(needle), std::string::npos) << r.out;
    EXPECT_FALSE(std::filesystem::exists(out / "grid.h5"));
    EXPECT_FALSE(std::filesystem::exists(out / "navmesh.h5"));
  };
  const std::string plan = (dir / "modules/03/plan.png").string();
  write_text(dir / "trunc.png", floorcast::core::read_file(plan).substr(0, 60));
  refuse("grid --pixel-size 0.01 " + (dir / "trunc.png").string(), "trunc.png");
  {
    // A BMP header declaring 100000 x 100000 pixels and no pixel data.
    std::string bmp(54, '\0');
    auto put32 = [&](std::size_t at, std::uint32_t v) {
      for (std::size_t k = 0; k < 4; ++k) bmp[at + k] = char((v >> (8 * k)) & 0xff);
    };
    bmp[0] = 'B', bmp[1] = 'M';
    put32(14, 40);
    put32(18, 100000);
    put32(22, 100000);
    bmp[28] = 24;
    write_text(dir / "huge.bmp", bmp);
  }
  refuse("grid --pixel-size 0.01 " + (dir / "huge.bmp").string(), "100000 x 100000");
  refuse("grid --pixel-size 0.01 " + plan + " --seed 0.001,1", "inside a wall");
  refuse("grid --pixel-size 0.01 " + plan + " --res fast", "--res");
  // A print without its scale is refused (read at a guessed 1 cm it gave a grid of the wrong
  // size), and a failed run leaves no directory it created.
  refuse("grid " + plan, "--pixel-size");
  EXPECT_FALSE(std::filesystem::exists(dir / "bad"));
  refuse("grid --pixel-size 0.01 " + plan + " --res 10", "no free cell");
  EXPECT_FALSE(std::filesystem::exists(dir / "bad"));
  write_text(dir / "two.csv", "x,y\n0,0\n1,1\n");
  refuse("polygons " + (dir / "two.csv").string(), "two.csv:2: polyline 1 has 2 distinct points");
  write_text(dir / "nan.csv", "x,y\n0,0\n1,nan\n");
  refuse("polygons " + (dir / "nan.csv").string(), "nan.csv:3");
  write_text(dir / "bow.csv", "polyline,x,y\nb,0,0\nb,2,2\nb,2,0\nb,0,2\n");
  refuse("polygons " + (dir / "bow.csv").string(), "polyline b intersects itself");
  refuse("polygons --building " + (dir / "building.yaml").string() + " --module 9", "9");
  // A leak: only the preview is written, and the message says where.
  cv::Mat img(200, 300, CV_8UC1, cv::Scalar(255));
  cv::rectangle(img, cv::Point(0, 0), cv::Point(299, 199), cv::Scalar(0), 1);
  cv::line(img, cv::Point(100, 199), cv::Point(180, 199), cv::Scalar(255), 1);
  ASSERT_TRUE(cv::imwrite((dir / "leak.png").string(), img));
  refuse("grid --pixel-size 0.01 " + (dir / "leak.png").string() + " --seed 1,1",
         "leaks to the outside");
  EXPECT_TRUE(std::filesystem::exists(dir / "bad/preview.png"));
  // ... and closing outer openings up to 1 m seals the 0.8 m one.
  const CliRun closed = run("grid --pixel-size 0.01 " + (dir / "leak.png").string() +
                            " --seed 1,1 --close-openings 1m --out " + (dir / "closed").string());
  EXPECT_EQ(closed.status, 0) << closed.out;
  EXPECT_NE(closed.out.find("closed outer openings at (1.4"), std::string::npos) << closed.out;
}

}  // namespace
}  // namespace floorcast::maptools
