// `floorcast service` as floorcast.service runs it: robot.yaml -> the `floorcast run` command
// line (the journal's first line), and a refusal to start is one line and exit 1.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "floorcast/testing/testing.hpp"

namespace floorcast {
namespace {

using ::testing::HasSubstr;

testing::CommandResult run(const std::string& args, const testing::TempDir& dir) {
  return testing::run_command(FLOORCAST_EXE, args, dir);
}

std::string robot_yaml(const testing::TempDir& dir, const std::string& extra = "") {
  return "bundle: " + (dir / "bundles/current").string() +
         "\nroomba: /dev/roomba\nlidar: serial:/dev/rplidar\n"
         "start: {mode: resume, module: 4}\nstate: " +
         (dir / "state.txt").string() + "\nconsole: {address: 127.0.0.1:8080}\n" + extra;
}

TEST(ServiceCommand, DryRunPrintsTheRunCommandLine) {
  testing::TempDir dir;
  testing::write_text(dir / "robot.yaml", robot_yaml(dir, "set: ['run.x=a b']\n"));
  auto r = run("service --config " + (dir / "robot.yaml").string() + " --dry-run", dir);
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_EQ(r.out, "floorcast run --bundle " + (dir / "bundles/current").string() +
                       " --roomba /dev/roomba --lidar serial:/dev/rplidar --global 4 --http "
                       "127.0.0.1:8080 --state " +
                       (dir / "state.txt").string() + " --set 'run.x=a b'\n");
  // Once the state file exists, a restart resumes from it.
  testing::write_text(dir / "state.txt", "");
  r = run("service --config " + (dir / "robot.yaml").string() + " --dry-run", dir);
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_THAT(r.out, HasSubstr(" --resume "));
}

TEST(ServiceCommand, ARefusalToStartIsOneLineAndExitOne) {
  testing::TempDir dir;
  testing::write_text(dir / "robot.yaml", robot_yaml(dir));
  const auto r = run("service --config " + (dir / "robot.yaml").string(), dir);
  EXPECT_EQ(r.code, 1);
  // The command line it runs, then floorcast run's own refusal (the bundle is not there).
  EXPECT_THAT(r.err, HasSubstr("floorcast service: " + (dir / "robot.yaml").string() +
                               ": floorcast run --bundle"));
  const auto last = r.err.substr(r.err.rfind('\n', r.err.size() - 2) + 1);
  EXPECT_THAT(last, HasSubstr("floorcast: "));
  EXPECT_THAT(last, HasSubstr((dir / "bundles/current").string())) << r.err;
}

TEST(ServiceCommand, AnInvalidRobotYamlIsRefusedBeforeAnythingRuns) {
  testing::TempDir dir;
  testing::write_text(dir / "robot.yaml", robot_yaml(dir, "speed: 3\n"));
  auto r = run("service --config " + (dir / "robot.yaml").string(), dir);
  EXPECT_EQ(r.code, 1);
  EXPECT_EQ(r.err, "floorcast: " + (dir / "robot.yaml").string() +
                       ":7: unknown key 'speed' (expected building, bundle, console, estimate, "
                       "events, floors, goal, lidar, mcl_config, quiet, record, roomba, "
                       "roomba_config, set, sounds, start, state, telemetry)\n");
  r = run("service --config " + (dir / "missing.yaml").string(), dir);
  EXPECT_EQ(r.code, 1);
  EXPECT_THAT(r.err, HasSubstr("missing.yaml"));
}

}  // namespace
}  // namespace floorcast
