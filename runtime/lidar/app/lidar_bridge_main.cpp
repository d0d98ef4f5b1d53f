// lidar-bridge: reads the RPLIDAR on a serial port and sends each revolution as UDP scan
// datagrams (docs/formats.md) to the runtime. Thin: options -> floorcast::lidar::run_bridge.
// Stops the scan and the motor on SIGINT/SIGTERM. A port that vanishes while it runs is closed
// and reopened with back-off (lidar::ReconnectingLidar), and sending resumes once the device is
// back. Errors (the port cannot be opened at start): "lidar-bridge: message", exit 1.
#include <CLI/CLI.hpp>
#include <atomic>
#include <cstdio>
#include <memory>
#include <string>

#include "floorcast/core/version.hpp"
#include "floorcast/io/serial_port.hpp"
#include "floorcast/io/signals.hpp"
#include "floorcast/lidar/bridge.hpp"
#include "floorcast/lidar/driver.hpp"
#include "floorcast/lidar/reconnecting.hpp"

int main(int argc, char** argv) {
  namespace fc = floorcast;
  CLI::App app{"lidar-bridge: RPLIDAR A1 on a serial port -> UDP scan datagrams"};
  app.set_version_flag("--version", std::string("lidar-bridge ") + fc::core::kVersion);
  std::string port, to = "127.0.0.1:5600", bind = "127.0.0.1:0";
  std::uint64_t count = 0;
  bool quiet = false;
  app.add_option("--port", port, "the RPLIDAR's serial port (/dev/rplidar, docs/hardware.md)")
      ->required();
  app.add_option("--to", to, "where the runtime listens (address:port)")->capture_default_str();
  app.add_option("--bind", bind, "the bridge's own address (the receiver's allowed sender)")
      ->capture_default_str();
  app.add_option("--count", count, "stop after this many revolutions (0: until SIGINT/SIGTERM)");
  app.add_flag("--quiet", quiet, "no per-second status line");
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return app.exit(e);
  }
  fc::io::install_stop_signals();
  try {
    fc::io::SteadyClock clock;
    // The port is reopened by path whenever it vanishes (a udev symlink such as /dev/rplidar
    // follows the device to its new ttyUSBn).
    bool modem_lines = true;
    const auto open_port = [&]() {
      auto tty = std::make_unique<fc::io::SerialPort>(port, clock);
      modem_lines = tty->has_modem_lines();
      auto* raw = tty.get();
      return fc::lidar::LidarPort{std::move(tty), [raw](bool on) { raw->set_dtr(on); }};
    };
    fc::lidar::DriverOptions dopt;
    dopt.report = [](const std::string& s) {
      std::fprintf(stderr, "lidar-bridge: %s\n", s.c_str());
    };
    fc::lidar::ReconnectOptions ropt;
    ropt.port_name = port;
    fc::lidar::ReconnectingLidar lidar(open_port, clock, dopt, ropt);
    const auto info = lidar.connect();
    std::fprintf(stderr,
                 "lidar-bridge: RPLIDAR model %u firmware %u.%02u hardware %u serial %s%s\n",
                 unsigned(info.model), unsigned(info.firmware_major), unsigned(info.firmware_minor),
                 unsigned(info.hardware), info.serial_hex().c_str(),
                 modem_lines ? "" : " (no modem lines: the motor is not switched)");
    fc::io::UdpSocket socket(fc::io::UdpEndpoint::parse(bind));
    fc::lidar::BridgeOptions bopt;
    bopt.to = fc::io::UdpEndpoint::parse(to);
    bopt.max_scans = count;
    fc::core::TimePoint last_report = clock.now();
    std::uint64_t since = 0;
    const auto stats = fc::lidar::run_bridge(
        lidar, socket, clock, bopt, fc::io::stop_flag(), [&](const fc::io::Scan& s) {
          ++since;
          if (quiet || clock.now() - last_report < fc::core::seconds(1.0)) return;
          std::fprintf(stderr, "lidar-bridge: %llu revolutions/s, %zu beams, sequence %u\n",
                       static_cast<unsigned long long>(since), s.size(), s.sequence);
          since = 0;
          last_report = clock.now();
        });
    std::fprintf(stderr,
                 "lidar-bridge: sent %llu revolutions in %llu datagrams (%llu not sent) to %s\n",
                 static_cast<unsigned long long>(stats.scans),
                 static_cast<unsigned long long>(stats.datagrams),
                 static_cast<unsigned long long>(stats.unsent), bopt.to.to_string().c_str());
  } catch (const std::exception& e) {
    std::fprintf(stderr, "lidar-bridge: %s\n", e.what());
    return 1;
  }
  return 0;
}
