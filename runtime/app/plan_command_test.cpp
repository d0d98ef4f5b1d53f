// `floorcast plan` end to end on the campus artifacts (skips when `make floors` has not run).
#include <gtest/gtest.h>
#include <sys/wait.h>

#include <cstdlib>
#include <fstream>
#include <sstream>

#include "floorcast/nav_testing/fixtures.hpp"
#include "floorcast/testing/testing.hpp"

namespace floorcast {
namespace {

using Run = testing::CommandResult;

Run run(const std::string& args, const testing::TempDir& dir) {
  return testing::run_command(FLOORCAST_EXE, args, dir);
}

TEST(PlanCommand, ModuleZeroToFourteenWritesTheRouteAndThePicture) {
  const auto floors = nav_testing::campus_floors(FLOORCAST_FLOORS_DIR);
  if (!floors)
    GTEST_SKIP() << "no campus artifacts in " << FLOORCAST_FLOORS_DIR << " (make floors)";
  testing::TempDir dir;
  const auto r =
      run("plan --floors " + floors->string() +
              " --building " FLOORCAST_BUILDING " --from 0:20.01,10.01 --to 14:17.51,10.01 --out " +
              (dir / "route.csv").string() + " --png " + (dir / "route.png").string(),
          dir);
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_NE(r.out.find("7 modules: 0 -(d00-01)-> 1"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("planning: "), std::string::npos) << r.out;
  std::ifstream csv(dir / "route.csv");
  std::string header, row;
  std::getline(csv, header);
  EXPECT_EQ(header, "module,x,y");
  std::getline(csv, row);
  EXPECT_EQ(row, "0,20.0100,10.0100");
  std::string last;
  while (std::getline(csv, row)) last = row;
  EXPECT_EQ(last, "14,17.5100,10.0100");
  EXPECT_GT(std::filesystem::file_size(dir / "route.png"), 1000u);
}

TEST(PlanCommand, RefusesAGoalInsideAnObstacleInOneLine) {
  const auto floors = nav_testing::campus_floors(FLOORCAST_FLOORS_DIR);
  if (!floors)
    GTEST_SKIP() << "no campus artifacts in " << FLOORCAST_FLOORS_DIR << " (make floors)";
  testing::TempDir dir;
  const auto r =
      run("plan --floors " + floors->string() +
              " --building " FLOORCAST_BUILDING " --from 0:20.01,10.01 --to 14:500,10 --out " +
              (dir / "route.csv").string(),
          dir);
  EXPECT_EQ(r.code, 1);
  EXPECT_NE(r.err.find("floorcast: goal (500, 10) in module 14 is not reachable"),
            std::string::npos)
      << r.err;
  EXPECT_FALSE(std::filesystem::exists(dir / "route.csv"));
}

TEST(PlanCommand, RejectsAMalformedPoint) {
  testing::TempDir dir;
  const auto r =
      run("plan --floors . --building " FLOORCAST_BUILDING " --from 0-1,2 --to 1:1,2 --out " +
              (dir / "route.csv").string(),
          dir);
  EXPECT_EQ(r.code, 1);
  EXPECT_NE(r.err.find("--from: '0-1,2': expected MODULE:x,y"), std::string::npos) << r.err;
}

}  // namespace
}  // namespace floorcast
