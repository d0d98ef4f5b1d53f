#pragma once
// /etc/floorcast/robot.yaml: what the robot's service runs (`floorcast service`, issue 17;
// docs/deployment.md#etcfloorcastrobotyaml). One file names the site (a deployed bundle, or a
// floors directory with its building.yaml), the two ports, the start mode, the goal, the console
// address and the run's files; `floorcast service` turns it into the arguments of `floorcast run`
// and runs that, so the service and a hand-typed run go through one parser and one loop.
//
// Every key is checked here, before any device is touched: an unknown key, a wrong type, a
// relative path (a service has no meaningful working directory) or a malformed pose is an error
// naming the file, the line and the key.
#include <filesystem>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "floorcast/core/geometry.hpp"
#include "floorcast/core/pose.hpp"

namespace floorcast::app {

enum class StartMode {
  resume,  // from `state` when that file exists, else `module` (globally, or at `pose`)
  global,  // global localization in `module`
  pose,    // at `pose` in `module`
};

struct RobotGoal {
  int module = 0;
  core::Vec2 point;  // m, in the module's frame
};

struct RobotYaml {
  std::string bundle;            // a deployed bundle (e.g. /var/lib/floorcast/bundles/current)
  std::string floors, building;  // or a `make floors` directory with its building.yaml
  std::string roomba;            // the Roomba's serial port (/dev/roomba)
  std::string lidar;             // serial:/dev/rplidar or udp://ADDR:PORT (lidar-bridge)
  StartMode start = StartMode::resume;
  std::optional<int> module;        // start module (required by global and pose)
  std::optional<core::Pose2> pose;  // start pose (m, m, rad; required by pose)
  std::optional<RobotGoal> goal;
  std::string console;  // ADDR:PORT of the map console; empty: none
  bool console_allow_remote = false;
  std::string state, events, estimate, telemetry, record;  // the run's files (absolute paths)
  std::string mcl_config, roomba_config, sounds;
  std::vector<std::string> set;  // `floorcast run --set` overrides, in order
  bool quiet = false;
};

// Parses robot.yaml's text; `source` names it in messages ("FILE:LINE: key: what is wrong").
RobotYaml parse_robot_yaml(std::string_view text, std::string_view source);
// Reads (at most 1 MiB) and parses the file.
RobotYaml load_robot_yaml(const std::filesystem::path& path);

// The arguments of `floorcast run` that `robot` stands for (without "run" itself). A resume
// start whose state file does not exist yet (the first boot) starts in `module` instead —
// at `pose` if one is given, else globally; without `module` it is refused.
std::vector<std::string> run_arguments(const RobotYaml& robot, bool state_file_exists);

}  // namespace floorcast::app
