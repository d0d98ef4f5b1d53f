// roomba-sim: a simulated Roomba on a pseudo-terminal. Thin: parses options, serves
// floorcast::sim_roomba::PtyServer, and reads fault injections from standard input, one a line:
//   bump left|right|both|none    cliff 0..3 on|off    drop left|right|both|none
//   passive    dead MS    garbage N    checksum N    stall MS    battery MV
// Errors: "roomba-sim: message", exit 1.
#include <CLI/CLI.hpp>
#include <iostream>
#include <sstream>
#include <thread>

#include "floorcast/core/error.hpp"
#include "floorcast/io/signals.hpp"
#include "floorcast/sim_roomba/pty_server.hpp"

namespace fc = floorcast;
namespace sim = floorcast::sim_roomba;

namespace {

void inject(sim::PtyServer& server, const std::string& line) {
  std::istringstream in(line);
  std::string what, arg, arg2;
  in >> what >> arg >> arg2;
  const auto now = server.clock().now();
  const auto both = [&](const std::string& a) {
    return std::pair<bool, bool>{a == "left" || a == "both", a == "right" || a == "both"};
  };
  if (what == "bump") {
    const auto [l, r] = both(arg);
    server.with_device([&](sim::OiDevice& d) { d.set_bumps(l, r); });
  } else if (what == "drop") {
    const auto [l, r] = both(arg);
    server.with_device([&](sim::OiDevice& d) { d.set_wheel_drops(l, r); });
  } else if (what == "cliff") {
    const std::size_t i = std::stoul(arg);
    server.with_device([&](sim::OiDevice& d) { d.set_cliff(i, arg2 == "on"); });
  } else if (what == "passive") {
    server.with_device([](sim::OiDevice& d) { d.drop_to_passive(); });
  } else if (what == "dead") {
    server.kill_port(std::chrono::milliseconds(std::stol(arg)));
  } else if (what == "garbage") {
    server.with_device([&](sim::OiDevice& d) { d.inject_garbage(std::stoul(arg)); });
  } else if (what == "checksum") {
    server.with_device([&](sim::OiDevice& d) { d.inject_bad_checksums(std::stoi(arg)); });
  } else if (what == "stall") {
    server.with_device(
        [&](sim::OiDevice& d) { d.stall_until(now + std::chrono::milliseconds(std::stol(arg))); });
  } else if (what == "battery") {
    server.with_device([&](sim::OiDevice& d) {
      d.set_battery(std::uint16_t(std::stoul(arg)), d.sensors().charge_mah,
                    d.sensors().capacity_mah);
    });
  } else if (!what.empty()) {
    fc::core::fail("unknown injection '", line, "'");
  }
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"roomba-sim: a simulated Roomba (iRobot Open Interface) on a pseudo-terminal"};
  std::string link;
  double scale = 1.0;
  app.add_option("--pty-link", link,
                 "symbolic link to create to the pty's slave (e.g. /tmp/roomba)")
      ->required();
  app.add_option("--time-scale", scale, "run the simulated clock this many times faster")
      ->check(CLI::PositiveNumber);
  CLI11_PARSE(app, argc, argv);
  try {
    fc::io::install_stop_signals();
    fc::io::SteadyClock clock(scale);
    sim::PtyServer server(clock, link);
    std::cout << "roomba-sim: serving " << server.port() << std::endl;
    std::thread input([&] {
      std::string line;
      while (!fc::io::stop_requested() && std::getline(std::cin, line)) {
        try {
          inject(server, line);
        } catch (const std::exception& e) {
          std::cerr << "roomba-sim: " << e.what() << std::endl;
        }
      }
    });
    input.detach();  // std::getline cannot be interrupted; the process ends under it
    while (!fc::io::stop_requested()) std::this_thread::sleep_for(std::chrono::milliseconds(20));
    return 0;
  } catch (const std::exception& e) {
    std::cerr << "roomba-sim: " << e.what() << std::endl;
    return 1;
  }
}
