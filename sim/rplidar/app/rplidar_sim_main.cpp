// rplidar-sim: an RPLIDAR A1 on a pseudo-terminal, seeing a rectangular room. Prints the
// device path (and makes --link a symlink to it) and serves until SIGINT/SIGTERM. Thin: options
// -> floorcast::sim_rplidar. Errors: "rplidar-sim: message", exit 1.
#include <CLI/CLI.hpp>
#include <atomic>
#include <cstdio>
#include <filesystem>
#include <string>
#include <thread>

#include "floorcast/core/error.hpp"
#include "floorcast/core/limits.hpp"
#include "floorcast/core/parse.hpp"
#include "floorcast/core/units.hpp"
#include "floorcast/core/version.hpp"
#include "floorcast/io/serial_port.hpp"
#include "floorcast/io/signals.hpp"
#include "floorcast/sim_rplidar/simulator.hpp"

int main(int argc, char** argv) {
  namespace fc = floorcast;
  namespace sim = floorcast::sim_rplidar;
  CLI::App app{"rplidar-sim: an RPLIDAR A1 on a pseudo-terminal"};
  app.set_version_flag("--version", std::string("rplidar-sim ") + fc::core::kVersion);
  std::string room = "6,4", pose = "2,1,90deg", noise, link;
  double health_error_after = 0;
  sim::SimOptions o;
  app.add_option("--room", room, "room width,height (m unless suffixed; corner at the origin)")
      ->capture_default_str();
  app.add_option("--pose", pose,
                 "the LIDAR's pose in the room x,y,heading (m, m, rad unless suffixed: 2,1,90deg)")
      ->capture_default_str();
  app.add_option("--hz", o.scan_hz, "revolutions per second")->capture_default_str();
  app.add_option("--nodes", o.nodes_per_revolution, "nodes per revolution")->capture_default_str();
  noise = fc::core::str_cat(o.noise_sigma_m, "m");
  app.add_option("--noise", noise, "range noise sigma (m unless suffixed)")->capture_default_str();
  app.add_option("--no-returns", o.no_return_probability, "probability of a no-return")
      ->capture_default_str();
  app.add_option("--broken", o.broken_node_probability, "probability of a broken node")
      ->capture_default_str();
  app.add_option("--seed", o.seed, "random seed")->capture_default_str();
  app.add_option("--health-error-after", health_error_after,
                 "seconds after start to enter protection stop (0: never)");
  app.add_option("--link", link, "make this path a symlink to the device (e.g. /tmp/rplidar)");
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return app.exit(e);
  }
  fc::io::install_stop_signals();
  try {
    const fc::core::Vec2 size = fc::core::parse_point(room, "--room");
    const fc::core::Pose2 p = fc::core::parse_pose(pose, "--pose");
    o.noise_sigma_m =
        fc::core::limits::kNonNegative.check(fc::core::parse_length_m(noise, "--noise"), "--noise");
    const sim::RectangleRoom world(0, 0, size.x, size.y, o.max_range_m);
    fc::io::SteadyClock clock;
    fc::io::Pty pty(clock);
    sim::RplidarSimulator lidar(pty, clock, world, o);
    lidar.set_pose(p);
    if (!link.empty()) pty.link(link);
    std::printf("%s\n", pty.slave_path().c_str());
    std::fflush(stdout);
    bool injected = false;
    while (!fc::io::stop_requested()) {
      lidar.step(clock.now() + std::chrono::milliseconds(5));
      if (health_error_after > 0 && !injected &&
          fc::core::to_seconds(clock.now()) >= health_error_after) {
        lidar.inject_health_error(0x8005);
        injected = true;
        std::fprintf(stderr, "rplidar-sim: health error 0x8005 injected\n");
      }
    }
    if (!link.empty()) std::filesystem::remove(link);
    const auto st = lidar.stats();
    std::fprintf(stderr, "rplidar-sim: %llu requests, %llu revolutions, %llu resets\n",
                 static_cast<unsigned long long>(st.requests),
                 static_cast<unsigned long long>(st.revolutions),
                 static_cast<unsigned long long>(st.resets));
  } catch (const std::exception& e) {
    std::fprintf(stderr, "rplidar-sim: %s\n", e.what());
    return 1;
  }
  return 0;
}
