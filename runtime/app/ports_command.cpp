// `floorcast ports [PORT ...]`: which serial port is the Roomba and which the RPLIDAR (issue 10,
// "Commissioning commands"). The appendices tell the user to "try both serial ports"; this
// probes each one the way the drivers talk to it and prints what answered, with the udev rule
// that pins it to /dev/roomba or /dev/rplidar (docs/hardware.md).
//
// The probe, per port, at 115200 8N1:
// 1. Listen for 100 ms. A port that talks unprompted is an RPLIDAR left scanning (nothing else
//    here streams on its own), so it is asked GET_INFO at once (the driver stops it first).
// 2. Otherwise ask the Open Interface: Start (128), then Sensors (142) for packet 35, the OI
//    mode: one byte 1..3 within 300 ms, and nothing after it, is a Roomba (Start leaves it in
//    Passive, where it does not move). The RPLIDAR ignores these bytes: its requests begin 0xA5.
// 3. Otherwise ask GET_INFO (0xA5 0x50): a valid descriptor and payload is an RPLIDAR.
#include <algorithm>
#include <array>
#include <cstdio>
#include <filesystem>
#include <memory>
#include <string>
#include <vector>

#include "commands.hpp"
#include "floorcast/core/error.hpp"
#include "floorcast/io/clock.hpp"
#include "floorcast/io/serial_port.hpp"
#include "floorcast/lidar/driver.hpp"
#include "floorcast/roomba/oi.hpp"
#include "udev_rules.hpp"

namespace {

namespace fs = std::filesystem;
namespace fc = floorcast;
using namespace std::chrono_literals;

struct PortsOptions {
  std::vector<std::string> ports;
  double timeout_s = 0.3;
  std::string sysfs = "/sys";  // where the USB identities are read (a fake tree in tests)
};

// Bytes that arrive on `port` until `deadline`.
std::size_t drain(fc::io::ByteStream& port, fc::core::TimePoint deadline) {
  std::array<std::uint8_t, 256> buf{};
  std::size_t n = 0;
  for (;;) {
    const std::size_t got = port.read(buf, deadline);
    if (got == 0) return n;
    n += got;
  }
}

struct Probe {
  std::string device;  // "roomba", "rplidar" or "" (nothing answered)
  std::string detail;
};

Probe probe_lidar(fc::io::SerialPort& port, const fc::io::Clock& clock, fc::core::Duration wait) {
  fc::lidar::DriverOptions d;
  d.response_timeout = std::max<fc::core::Duration>(wait, 500ms);
  fc::lidar::RplidarDriver lidar(port, clock, d);
  const auto info = lidar.get_info();
  const auto health = lidar.get_health();
  char text[160];
  std::snprintf(text, sizeof text, "RPLIDAR model %u, firmware %u.%02u, hardware %u, health %s",
                unsigned(info.model), unsigned(info.firmware_major), unsigned(info.firmware_minor),
                unsigned(info.hardware), fc::lidar::to_string(health.status));
  return {"rplidar", text};
}

Probe probe_port(const std::string& path, fc::core::Duration wait) {
  const fc::io::SteadyClock clock;
  fc::io::SerialOptions so;
  so.exclusive = false;  // a probe must not lock out the process that owns the port
  fc::io::SerialPort port(path, clock, so);
  port.flush();
  if (drain(port, clock.now() + fc::core::seconds(0.1)) > 0) return probe_lidar(port, clock, wait);
  std::vector<std::uint8_t> ask = fc::roomba::encode_start();
  const auto sensors = fc::roomba::encode_sensors(35);
  ask.insert(ask.end(), sensors.begin(), sensors.end());
  port.write(ask);
  std::array<std::uint8_t, 1> mode{};
  if (port.read(mode, clock.now() + wait) == 1 && mode[0] >= 1 && mode[0] <= 3 &&
      drain(port, clock.now() + fc::core::seconds(0.05)) == 0)
    return {"roomba", std::string("Roomba Open Interface, mode ") +
                          fc::roomba::to_string(fc::roomba::Mode(mode[0]))};
  try {
    return probe_lidar(port, clock, wait);
  } catch (const fc::core::Error&) {
    return {"", "no answer to the Open Interface or to RPLIDAR GET_INFO"};
  }
}

std::vector<std::string> candidate_ports() {
  std::vector<std::string> out;
  std::error_code ec;
  for (const auto& e : fs::directory_iterator("/dev", ec)) {
    const std::string n = e.path().filename().string();
    if (n.starts_with("ttyUSB") || n.starts_with("ttyACM") || n == "roomba" || n == "rplidar")
      out.push_back(e.path().string());
  }
  std::sort(out.begin(), out.end());
  return out;
}

void run_ports(const PortsOptions& o) {
  if (!(o.timeout_s > 0) || o.timeout_s > 10)
    fc::core::fail("ports: --timeout ", o.timeout_s, " s outside (0, 10]");
  const std::vector<std::string> ports = o.ports.empty() ? candidate_ports() : o.ports;
  if (ports.empty()) {
    std::printf("no serial ports (/dev/ttyUSB*, /dev/ttyACM*): is the USB cable plugged in?\n");
    return;
  }
  std::vector<fc::app::FoundDevice> found;
  for (const auto& path : ports) {
    Probe p;
    try {
      p = probe_port(path, fc::core::seconds(o.timeout_s));
    } catch (const std::exception& e) {
      p = {"", std::string("cannot probe: ") + e.what()};
    }
    const fc::app::UsbIdentity id = fc::app::usb_identity(path, o.sysfs);
    std::printf("%s: %s: %s", path.c_str(), p.device.empty() ? "unknown" : p.device.c_str(),
                p.detail.c_str());
    if (!id.vendor.empty())
      std::printf(" (usb %s:%s%s%s)", id.vendor.c_str(), id.product.c_str(),
                  id.serial.empty() ? "" : " serial ", id.serial.c_str());
    std::printf("\n");
    if (!p.device.empty() && !id.empty()) found.push_back({path, p.device, id});
  }
  const std::string advice = fc::app::udev_advice(found);
  if (!advice.empty()) std::printf("\n%s", advice.c_str());
}

}  // namespace

void floorcast::app::add_ports_command(CLI::App& app) {
  auto o = std::make_shared<PortsOptions>();
  auto* cmd = app.add_subcommand(
      "ports", "find which serial port is the Roomba and which the RPLIDAR (probes each)");
  cmd->add_option("ports", o->ports, "ports to probe (default: /dev/ttyUSB*, /dev/ttyACM*)");
  cmd->add_option("--timeout", o->timeout_s, "wait this long for each answer (s)")
      ->capture_default_str();
  cmd->add_option("--sysfs", o->sysfs, "read USB identities below this sysfs root (tests)")
      ->capture_default_str();
  cmd->callback([o] { run_ports(*o); });
}
