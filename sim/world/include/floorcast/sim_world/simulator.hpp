#pragma once
// floorcast-sim as a library function (docs/simulator.md): the World stepped in real time on
// one io::SteadyClock (scaled by --time-scale), the Roomba's Open Interface on a pty
// (sim_roomba::PtyServer, whose encoders count the world's wheel travel and whose bumper is the
// world's), the RPLIDAR on a pty (sim_rplidar::PtyServer over the world's LidarView) served
// as it is, or read in-process by the real bridge code (lidar::RplidarDriver + run_bridge) and
// sent as the real UDP scan datagrams; the ready file, truth.csv, wheels.csv, events.csv and a
// picture of the true trajectory per module.
#include <atomic>
#include <filesystem>
#include <functional>
#include <optional>
#include <string>
#include <string_view>

#include "floorcast/io/udp_socket.hpp"
#include "floorcast/sim_rplidar/simulator.hpp"
#include "floorcast/sim_world/world.hpp"

namespace floorcast::sim_world {

// A time on the simulator's clock and a span after it: "T:D", seconds (--lidar-silent,
// --roomba-drop).
struct Window {
  double t_s = 0, duration_s = 0;
};
struct Kidnap {
  double t_s = 0;
  ModulePose to;
};
enum class LidarLink { Udp, Serial };

struct SimulatorOptions {
  std::filesystem::path floors_dir, building_file;
  ModulePose start;
  double time_scale = 1.0;
  std::optional<std::filesystem::path> out_dir;
  LidarLink lidar = LidarLink::Udp;
  io::UdpEndpoint lidar_to = io::UdpEndpoint::loopback(5555);
  std::string roomba_link;  // "" : the bare pty slave path
  std::optional<Kidnap> kidnap;
  std::optional<Window> lidar_silent, roomba_drop;
  std::optional<std::filesystem::path> ready_file;
  std::optional<double> duration_s;  // of simulated time
  WorldOptions world;
  sim_rplidar::SimOptions lidar_device = default_lidar();
  core::Duration truth_period = std::chrono::milliseconds(50);

  static sim_rplidar::SimOptions default_lidar();
  void validate() const;  // throws naming the option
};

struct SimulatorSummary {
  double sim_seconds = 0;
  std::uint64_t steps = 0, late_steps = 0;  // steps run more than 5 steps behind the clock
  std::uint64_t revolutions = 0, bridge_scans = 0;
};

// Runs until `stop` is set or duration_s of simulated time passed; writes the outputs and
// returns. `log` receives one line per event and problem.
SimulatorSummary run_simulator(const SimulatorOptions& options, const std::atomic<bool>& stop,
                               const std::function<void(const std::string&)>& log);

// The option texts, parsed with messages that name the option: "T:D" (seconds), "M:x,y,theta"
// (metres, radians), "T:M:x,y,theta", "udp:HOST:PORT" | "serial".
Window parse_window(std::string_view text, std::string_view what);
ModulePose parse_module_pose(std::string_view text, std::string_view what);
Kidnap parse_kidnap(std::string_view text);
void parse_lidar(std::string_view text, SimulatorOptions& into);

// `floorcast-sim` itself: parses argv, runs, prints "floorcast-sim: message" and returns 1 on
// an error; SIGINT/SIGTERM end the run normally (0).
int run_cli(int argc, char** argv);

}  // namespace floorcast::sim_world
