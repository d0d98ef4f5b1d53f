// `floorcast follow-sim` end to end on a synthetic module (a 6 x 3 m room, written as
// navmesh.h5 with a one-module building.yaml; no rays.h5, so the LIDAR reads the drawn walls),
// and once on the campus (skips without `make floors`).
#include <gtest/gtest.h>

#include <fstream>

#include "floorcast/artifacts/navmesh.hpp"
#include "floorcast/nav_testing/fixtures.hpp"
#include "floorcast/testing/testing.hpp"

namespace floorcast {
namespace {

using Run = testing::CommandResult;

Run run(const std::string& args, const testing::TempDir& dir) {
  return testing::run_command(FLOORCAST_EXE, args, dir);
}

// DIR/floors/00/navmesh.h5 and DIR/building.yaml: the mesh covers [0.2, 5.8] x [0.2, 2.8] (the
// room eroded by 0.2 m), the drawn walls are the room [0, 6] x [0, 3].
void write_room(const testing::TempDir& dir) {
  auto m = nav_testing::grid_mesh(28, 13, 0.2, {}, {0.2, 0.2});
  m.free_space = {{{{0, 0}, {6, 0}, {6, 3}, {0, 3}}, {}}};
  m.eroded = {{{{0.2, 0.2}, {5.8, 0.2}, {5.8, 2.8}, {0.2, 2.8}}, {}}};
  std::filesystem::create_directories(dir / "floors/00");
  std::ofstream(dir / "plan.png") << "not read: follow-sim needs the module's artifacts only";
  artifacts::NavMeshProvenance provenance;
  provenance.source = "follow_sim_command_test";
  artifacts::write_navmesh_file(dir / "floors/00/navmesh.h5", m, provenance);
  std::ofstream(dir / "building.yaml") << "format_version: 1\n"
                                          "name: room\n"
                                          "modules:\n"
                                          "  - id: 0\n"
                                          "    name: room\n"
                                          "    plan: plan.png\n"
                                          "    floor: 0\n"
                                          "    building_offset_m: [0, 0]\n"
                                          "    seeds: [[1, 1]]\n";
}

std::string args(const testing::TempDir& dir, const std::string& rest) {
  return "follow-sim --floors " + (dir / "floors").string() + " --building " +
         (dir / "building.yaml").string() + " " + rest;
}

TEST(FollowSimCommand, DrivesRoundTheBoxesAndWritesTheTrajectoryAndThePicture) {
  testing::TempDir dir;
  write_room(dir);
  const auto r =
      run(args(dir, "--module 0 --from 0.6,0.8 --to 5.4,0.8 --boxes 1 --seed 2 --out " +
                        (dir / "traj.csv").string() + " --png " + (dir / "traj.png").string()),
          dir);
  ASSERT_EQ(r.code, 0) << r.out << r.err;
  EXPECT_NE(r.out.find("1 boxes, LIDAR from the drawn walls"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("reached after "), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("0 bumps"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("box contact no"), std::string::npos) << r.out;
  std::ifstream csv(dir / "traj.csv");
  std::string header, first, row, last;
  std::getline(csv, header);
  EXPECT_EQ(header, "t,x,y,theta");
  std::getline(csv, first);
  EXPECT_EQ(first.rfind("0.00,0.6000,0.8000,", 0), 0u) << first;
  int rows = 1;
  double max_dy = 0.0;
  while (std::getline(csv, row)) {
    last = row;
    ++rows;
    double t, x, y, th;
    ASSERT_EQ(std::sscanf(row.c_str(), "%lf,%lf,%lf,%lf", &t, &x, &y, &th), 4) << row;
    max_dy = std::max(max_dy, std::abs(y - 0.8));
  }
  EXPECT_GT(rows, 100);     // 4.8 m at <= 0.35 m/s: well over 10 s of 0.1 s steps
  EXPECT_GT(max_dy, 0.25);  // the box on the line made it swerve
  double t, x, y, th;
  ASSERT_EQ(std::sscanf(last.c_str(), "%lf,%lf,%lf,%lf", &t, &x, &y, &th), 4);
  EXPECT_NEAR(x, 5.4, 0.2);
  EXPECT_NEAR(y, 0.8, 0.2);
  EXPECT_GT(std::filesystem::file_size(dir / "traj.png"), 1000u);
}

TEST(FollowSimCommand, RefusesAnUnknownModuleAndAGoalOffTheMeshInOneLine) {
  testing::TempDir dir;
  write_room(dir);
  auto r =
      run(args(dir, "--module 3 --from 0.6,0.8 --to 5.4,0.8 --out " + (dir / "traj.csv").string()),
          dir);
  EXPECT_EQ(r.code, 1);
  EXPECT_NE(r.err.find("no module 3"), std::string::npos) << r.err;
  r = run(args(dir, "--module 0 --from 0.6,0.8 --to 50,0.8 --out " + (dir / "traj.csv").string()),
          dir);
  EXPECT_EQ(r.code, 1);
  EXPECT_NE(r.err.find("goal (50, 0.8) in module 0 is not reachable"), std::string::npos) << r.err;
  r = run(args(dir, "--module 0 --from 0.6,0.8 --to 5.4,0.8 --boxes -1 --out " +
                        (dir / "traj.csv").string()),
          dir);
  EXPECT_EQ(r.code, 1);
  EXPECT_NE(r.err.find("--boxes -1: expected 0 .. 1000"), std::string::npos) << r.err;
  EXPECT_FALSE(std::filesystem::exists(dir / "traj.csv"));
  // An output naming an input (issue 16): the mesh and the manifest are kept.
  const std::string mesh = testing::read_text(dir / "floors/00/navmesh.h5");
  r = run(args(dir, "--module 0 --from 0.6,0.8 --to 5.4,0.8 --out " +
                        (dir / "floors/00/navmesh.h5").string()),
          dir);
  EXPECT_EQ(r.code, 1);
  EXPECT_NE(r.err.find("--out"), std::string::npos) << r.err;
  r = run(args(dir, "--module 0 --from 0.6,0.8 --to 5.4,0.8 --out " + (dir / "traj.csv").string() +
                        " --png " + (dir / "building.yaml").string()),
          dir);
  EXPECT_EQ(r.code, 1);
  EXPECT_NE(r.err.find("--png"), std::string::npos) << r.err;
  EXPECT_EQ(testing::read_text(dir / "floors/00/navmesh.h5"), mesh);
  EXPECT_FALSE(std::filesystem::exists(dir / "traj.csv"));
}

TEST(FollowSimCommand, OnTheCampusWithTheModulesRayTable) {
  const auto floors = nav_testing::campus_floors(FLOORCAST_FLOORS_DIR);
  if (!floors)
    GTEST_SKIP() << "no campus artifacts in " << FLOORCAST_FLOORS_DIR << " (make floors)";
  testing::TempDir dir;
  const auto r = run("follow-sim --floors " + floors->string() +
                         " --building " FLOORCAST_BUILDING
                         " --module 5 --from 20.01,10.01 --to 5,5 --boxes 5 --seed 3 --out " +
                         (dir / "traj.csv").string(),
                     dir);
  ASSERT_EQ(r.code, 0) << r.out << r.err;
  EXPECT_NE(r.out.find("LIDAR from rays.h5"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("reached after"), std::string::npos) << r.out;
}

}  // namespace
}  // namespace floorcast
