// robot.yaml (robot_yaml.hpp): the shipped file parses, every key reaches the `floorcast run`
// arguments, and each kind of mistake names the file, the line and the key.
#include "robot_yaml.hpp"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "floorcast/core/error.hpp"

namespace floorcast::app {
namespace {

using ::testing::ElementsAre;
using ::testing::HasSubstr;

std::string error_of(const std::string& text) {
  try {
    parse_robot_yaml(text, "robot.yaml");
  } catch (const core::Error& e) {
    return e.what();
  }
  return "(accepted)";
}

const std::string kMinimal =
    "bundle: /var/lib/floorcast/bundles/current\n"
    "roomba: /dev/roomba\n"
    "lidar: serial:/dev/rplidar\n";

TEST(RobotYaml, TheShippedFileParses) {
  const RobotYaml r = load_robot_yaml(FLOORCAST_ROBOT_YAML);
  EXPECT_EQ(r.bundle, "/var/lib/floorcast/bundles/current");
  EXPECT_EQ(r.roomba, "/dev/roomba");
  EXPECT_EQ(r.start, StartMode::resume);
  EXPECT_EQ(r.module, 0);
  EXPECT_EQ(r.console, "127.0.0.1:8080");
  EXPECT_THAT(run_arguments(r, true),
              ElementsAre("--bundle", "/var/lib/floorcast/bundles/current", "--roomba",
                          "/dev/roomba", "--lidar", "serial:/dev/rplidar", "--resume", "--http",
                          "127.0.0.1:8080", "--state", "/var/lib/floorcast/state.txt", "--events",
                          "/var/lib/floorcast/events.csv", "--config",
                          "/usr/share/floorcast/config/roomba.yaml"));
}

TEST(RobotYaml, EveryKeyBecomesItsRunOption) {
  const RobotYaml r = parse_robot_yaml(
      "floors: /srv/floors\n"
      "building: /srv/data/building.yaml\n"
      "roomba: /dev/ttyUSB0\n"
      "lidar: udp://0.0.0.0:5600\n"
      "start: {mode: pose, module: 3, pose: [20.5, 10, -1.5]}\n"
      "goal: {module: 14, point: [17.5, 10.25]}\n"
      "console: {address: 0.0.0.0:8080, allow_remote: true}\n"
      "state: /var/lib/floorcast/state.txt\n"
      "events: /var/lib/floorcast/events.csv\n"
      "estimate: /var/lib/floorcast/estimate.csv\n"
      "telemetry: /var/lib/floorcast/telemetry.csv\n"
      "record: /var/lib/floorcast/run.flog\n"
      "mcl_config: /etc/floorcast/mcl.yaml\n"
      "roomba_config: /etc/floorcast/roomba.yaml\n"
      "sounds: /usr/share/floorcast/sounds\n"
      "set: [particles.count=800, run.lift_ride_s_per_floor=12]\n"
      "quiet: true\n",
      "robot.yaml");
  EXPECT_THAT(
      run_arguments(r, false),
      ElementsAre("--floors", "/srv/floors", "--building", "/srv/data/building.yaml", "--roomba",
                  "/dev/ttyUSB0", "--lidar", "udp://0.0.0.0:5600", "--start", "3:20.5,10,-1.5",
                  "--goal", "14:17.5,10.25", "--http", "0.0.0.0:8080", "--http-allow-remote",
                  "--state", "/var/lib/floorcast/state.txt", "--events",
                  "/var/lib/floorcast/events.csv", "--estimate", "/var/lib/floorcast/estimate.csv",
                  "--telemetry", "/var/lib/floorcast/telemetry.csv", "--record",
                  "/var/lib/floorcast/run.flog", "--config", "/etc/floorcast/mcl.yaml",
                  "--roomba-config", "/etc/floorcast/roomba.yaml", "--sounds",
                  "/usr/share/floorcast/sounds", "--set", "particles.count=800", "--set",
                  "run.lift_ride_s_per_floor=12", "--quiet"));
}

TEST(RobotYaml, ResumeFallsBackToTheModuleOnTheFirstBoot) {
  const RobotYaml global = parse_robot_yaml(
      kMinimal + "start: {mode: resume, module: 2}\nstate: /var/lib/floorcast/s.txt\n", "r");
  EXPECT_THAT(run_arguments(global, true), ::testing::Contains("--resume"));
  const auto first = run_arguments(global, false);
  EXPECT_THAT(first, ::testing::Not(::testing::Contains("--resume")));
  EXPECT_THAT(first, ::testing::Contains("--global"));
  EXPECT_THAT(first, ::testing::Contains("2"));

  const RobotYaml posed = parse_robot_yaml(
      kMinimal + "start: {mode: resume, module: 2, pose: [1, 2, 0.5]}\nstate: /s.txt\n", "r");
  EXPECT_THAT(run_arguments(posed, false), ::testing::Contains("2:1,2,0.5"));

  const RobotYaml bare =
      parse_robot_yaml(kMinimal + "start: {mode: resume}\nstate: /var/lib/floorcast/s.txt\n", "r");
  EXPECT_THAT(run_arguments(bare, true), ::testing::Contains("--resume"));
  try {
    run_arguments(bare, false);
    ADD_FAILURE() << "a first boot without start.module was accepted";
  } catch (const core::Error& e) {
    EXPECT_THAT(e.what(), HasSubstr("does not exist yet"));
  }
}

TEST(RobotYaml, RefusesNamingFileLineAndKey) {
  const std::string start = "start: {mode: global, module: 1}\n";
  EXPECT_THAT(error_of(kMinimal + start + "colour: red\n"),
              HasSubstr("robot.yaml:5: unknown key 'colour'"));
  EXPECT_THAT(error_of(kMinimal + "start:\n  mode: global\n  module: 1\n  speed: 2\n"),
              HasSubstr("robot.yaml:7: unknown key 'start.speed' (expected mode, module, pose)"));
  EXPECT_THAT(error_of(kMinimal + "start: {mode: global, module: -1}\n"),
              HasSubstr("robot.yaml:4: start.module: expected a module id"));
  EXPECT_THAT(error_of(kMinimal + "start: {mode: global, module: one}\n"),
              HasSubstr("start.module: expected a module id"));
  EXPECT_THAT(error_of(kMinimal + "start: {mode: sideways, module: 1}\n"),
              HasSubstr("start.mode: 'sideways': expected resume, global or pose"));
  EXPECT_THAT(error_of(kMinimal + "start: {mode: pose, module: 1, pose: [1, 2]}\n"),
              HasSubstr("start.pose: expected [x, y, theta]"));
  EXPECT_THAT(error_of(kMinimal + "start: {mode: pose, module: 1, pose: [1, 2, x]}\n"),
              HasSubstr("start.pose[2]: 'x' is not a number (rad, or with a unit"));
  EXPECT_THAT(error_of(kMinimal + start + "quiet: maybe\n"),
              HasSubstr("robot.yaml:5: quiet: expected true or false"));
  EXPECT_THAT(error_of(kMinimal + start + "state: state.txt\n"),
              HasSubstr("robot.yaml:5: state: 'state.txt' is not an absolute path"));
  EXPECT_THAT(error_of(kMinimal + start + "state: [a]\n"), HasSubstr("state: expected a string"));
  EXPECT_THAT(error_of(kMinimal + start + "roomba: /dev/ttyUSB1\n"),
              HasSubstr("robot.yaml:5: roomba given twice"));
  EXPECT_THAT(error_of("bundle: /b\nroomba: /dev/roomba\nlidar: /dev/rplidar\n" + start),
              HasSubstr("robot.yaml:3: lidar: '/dev/rplidar': expected serial:"));
  EXPECT_THAT(error_of("bundle: /b\nroomba: /dev/roomba\nlidar: udp://nowhere:x\n" + start),
              HasSubstr("robot.yaml:3: lidar:"));
  EXPECT_THAT(error_of(kMinimal + start + "console: {address: 0.0.0.0:8080}\n"),
              HasSubstr("console.address: '0.0.0.0:8080' is not a loopback address"));
  EXPECT_THAT(error_of(kMinimal + start + "console: {address: 127.0.0.1:http}\n"),
              HasSubstr("robot.yaml:5: console.address:"));
  EXPECT_THAT(error_of(kMinimal + start + "goal: {module: 3}\n"),
              HasSubstr("goal: needs both module and point"));
  EXPECT_THAT(error_of(kMinimal + start + "set: [particles.count]\n"),
              HasSubstr("set[0]: 'particles.count': expected section.key=value"));
  EXPECT_THAT(error_of(kMinimal + start + "bundle: [\n"), HasSubstr("robot.yaml:"));
}

// The start pose and the goal take the unit suffixes of --start and --goal (issue 14): bare
// numbers are metres and radians; a unit of another kind is refused naming line and key.
TEST(RobotYaml, PoseAndGoalTakeUnits) {
  const RobotYaml r = parse_robot_yaml(kMinimal +
                                           "start:\n  mode: pose\n  module: 3\n"
                                           "  pose: [2m, 150cm, 90deg]\n"
                                           "goal:\n  module: 4\n  point: [1500mm, 2.5]\n",
                                       "robot.yaml");
  ASSERT_TRUE(r.pose && r.goal);
  EXPECT_DOUBLE_EQ(r.pose->x, 2.0);
  EXPECT_DOUBLE_EQ(r.pose->y, 1.5);
  EXPECT_NEAR(r.pose->theta, 3.14159265358979 / 2, 1e-12);
  EXPECT_DOUBLE_EQ(r.goal->point.x, 1.5);
  EXPECT_DOUBLE_EQ(r.goal->point.y, 2.5);
  EXPECT_EQ(error_of(kMinimal + "start:\n  mode: pose\n  module: 3\n  pose: [2deg, 1, 0]\n"),
            "robot.yaml:7: start.pose[0]: '2deg' is an angle, but the key is a length in m (a "
            "bare number, or mm, cm, m)");
  EXPECT_EQ(error_of(kMinimal + "start:\n  mode: pose\n  module: 3\n  pose: [2, 1, 5cm]\n"),
            "robot.yaml:7: start.pose[2]: '5cm' is a length, but the key is an angle in rad (a "
            "bare number, or rad, deg)");
}

TEST(RobotYaml, RefusesIncompleteFiles) {
  const std::string start = "start: {mode: global, module: 1}\n";
  EXPECT_THAT(error_of(""), HasSubstr("robot.yaml: empty"));
  EXPECT_THAT(error_of("- a\n"), HasSubstr("expected a mapping"));
  EXPECT_THAT(error_of("bundle: /b\nlidar: serial:/dev/rplidar\n" + start),
              HasSubstr("roomba is required"));
  EXPECT_THAT(error_of("bundle: /b\nroomba: /dev/roomba\n" + start),
              HasSubstr("lidar is required"));
  EXPECT_THAT(error_of("roomba: /dev/roomba\nlidar: serial:/dev/rplidar\n" + start),
              HasSubstr("bundle (a deployed bundle), or floors with building, is required"));
  EXPECT_THAT(error_of(kMinimal + "floors: /f\n" + start), HasSubstr("not both"));
  EXPECT_THAT(error_of(kMinimal), HasSubstr("start is required"));
  EXPECT_THAT(error_of(kMinimal + "start: {mode: resume, module: 1}\n"),
              HasSubstr("robot.yaml:4: start: mode resume needs state"));
  EXPECT_THAT(error_of(kMinimal + "start: {mode: global}\n"),
              HasSubstr("start: mode global needs module"));
  EXPECT_THAT(error_of(kMinimal + "start: {mode: pose, module: 1}\n"),
              HasSubstr("start: mode pose needs module and pose"));
}

}  // namespace
}  // namespace floorcast::app
