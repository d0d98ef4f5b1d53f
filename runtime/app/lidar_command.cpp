// floorcast lidar --port P info|health
// floorcast lidar --port P scan --count N [--out scan.csv] [--png scan.png]
// floorcast lidar --udp 127.0.0.1:5600 scan --count N [--out scan.csv] [--png scan.png]
// Thin: options -> floorcast::lidar (driver, UDP receiver, CSV), and the polar plot drawn with
// floorcast::picture. Errors: "floorcast: message", exit 1.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <memory>
#include <string>
#include <vector>

#include "commands.hpp"
#include "floorcast/core/error.hpp"
#include "floorcast/io/clock.hpp"
#include "floorcast/lidar/driver.hpp"
#include "floorcast/lidar/scan_csv.hpp"
#include "floorcast/io/serial_port.hpp"
#include "floorcast/lidar/udp_receiver.hpp"
#include "floorcast/picture/picture.hpp"

namespace fc = floorcast;

namespace {

struct LidarOptions {
  std::string port, udp, allow = "127.0.0.1";
  double max_age_s = 0.4, timeout_s = 3.0;
  std::size_t count = 1;
  std::string out, png;
};

// A polar plot in the LIDAR frame: +x (the RPLIDAR's forward mark) to the right, +y up, rings
// every metre, one colour per revolution; no-returns are left out.
void plot_scans(const std::vector<fc::io::Scan>& scans, const std::string& path) {
  namespace pic = fc::picture;
  double r_max = 1.0;
  for (const auto& s : scans)
    for (const float r : s.range_m) r_max = std::max(r_max, double(r));
  r_max = std::ceil(r_max);
  const int side = 800;
  pic::Canvas canvas(side, side);
  pic::MapCanvas map(canvas, {-r_max, -r_max}, side / (2 * r_max));
  for (int ring = 1; ring <= int(r_max); ++ring)
    map.circle({0, 0}, ring * map.pixels_per_m(), pic::kLightGrey);
  map.line({-r_max, 0}, {r_max, 0}, pic::kLightGrey);
  map.line({0, -r_max}, {0, r_max}, pic::kLightGrey);
  const pic::Rgb colours[] = {pic::kBlue, pic::kGreen, pic::kOrange, pic::kPurple, pic::kBlack};
  for (std::size_t k = 0; k < scans.size(); ++k)
    for (std::size_t i = 0; i < scans[k].size(); ++i) {
      const double r = scans[k].range_m[i], b = scans[k].bearing_rad[i];
      if (r > 0) map.disc({r * std::cos(b), r * std::sin(b)}, 2.0, colours[k % 5]);
    }
  map.line({0, 0}, {0.5, 0}, pic::kRed, 2);  // the LIDAR's +x
  map.disc({0, 0}, 4.0, pic::kRed);
  pic::write_png(canvas, path);
}

void print_scan(std::size_t k, const fc::io::Scan& s) {
  const auto none = std::count(s.range_m.begin(), s.range_m.end(), 0.0f);
  std::printf("scan %zu: sequence %u, %zu beams, %ld no-return, t %.3f s\n", k, s.sequence,
              s.size(), long(none), fc::core::to_seconds(s.stamp));
}

void collect(fc::io::ScanSource& source, const fc::io::Clock& clock, const LidarOptions& o) {
  std::vector<fc::io::Scan> scans;
  fc::io::Scan s(4096);
  while (scans.size() < o.count) {
    if (!source.next(clock.now() + fc::core::seconds(o.timeout_s), s))
      fc::core::fail("lidar scan: no revolution within ", o.timeout_s, " s (", scans.size(), " of ",
                     o.count, " received)");
    print_scan(scans.size(), s);
    scans.push_back(s);
  }
  if (!o.out.empty()) fc::lidar::write_scans_csv(o.out, scans);
  if (!o.png.empty()) plot_scans(scans, o.png);
}

void run(const std::string& what, const LidarOptions& o) {
  if (o.port.empty() == o.udp.empty())
    fc::core::fail("lidar: give exactly one of --port and --udp");
  if (o.count == 0) fc::core::fail("lidar scan: --count must be at least 1");
  fc::io::SteadyClock clock;
  if (!o.udp.empty()) {
    if (what != "scan")
      fc::core::fail("lidar ", what, ": needs the device (--port); over UDP only scan");
    fc::lidar::ReceiverOptions ro;
    ro.bind = fc::io::UdpEndpoint::parse(o.udp);
    ro.allowed_sender = fc::io::UdpEndpoint::parse(o.allow);
    ro.max_age = fc::core::seconds(o.max_age_s);
    fc::lidar::UdpScanReceiver rx(clock, ro);
    collect(rx, clock, o);
    return;
  }
  fc::io::SerialPort tty(o.port, clock);
  fc::lidar::DriverOptions d;
  d.set_dtr = [&tty](bool on) { tty.set_dtr(on); };
  d.report = [](const std::string& s) { std::fprintf(stderr, "floorcast lidar: %s\n", s.c_str()); };
  fc::lidar::RplidarDriver lidar(tty, clock, d);
  if (what == "info") {
    const auto info = lidar.get_info();
    std::printf("model: %u\nfirmware: %u.%02u\nhardware: %u\nserial: %s\n", unsigned(info.model),
                unsigned(info.firmware_major), unsigned(info.firmware_minor),
                unsigned(info.hardware), info.serial_hex().c_str());
  } else if (what == "health") {
    const auto h = lidar.get_health();
    std::printf("status: %s\nerror_code: 0x%04x\n", fc::lidar::to_string(h.status),
                unsigned(h.error_code));
    if (h.status == fc::lidar::HealthStatus::Error)
      fc::core::fail("lidar health: error 0x", std::hex, h.error_code,
                     " (protection stop; `scan` resets it once)");
  } else {
    collect(lidar, clock, o);
    lidar.stop();
  }
}

}  // namespace

void floorcast::app::add_lidar_command(CLI::App& app) {
  auto o = std::make_shared<LidarOptions>();
  auto* cmd = app.add_subcommand("lidar", "talk to the RPLIDAR: info, health, scan");
  cmd->require_subcommand(1);
  cmd->add_option("--port", o->port, "the RPLIDAR's serial port (/dev/rplidar)");
  cmd->add_option("--udp", o->udp, "receive lidar-bridge datagrams on this address:port");
  cmd->add_option("--allow", o->allow, "the allowed UDP sender (address[:port]; 0.0.0.0: any)")
      ->capture_default_str();
  cmd->add_option("--max-age", o->max_age_s, "UDP: drop revolutions older than this (s)")
      ->capture_default_str();
  cmd->add_option("--timeout", o->timeout_s, "wait at most this long for each revolution (s)")
      ->capture_default_str();
  const auto action = [o](const std::string& what) {
    return [o, what] {
      try {
        run(what, *o);
      } catch (const std::exception& e) {
        std::fprintf(stderr, "floorcast: %s\n", e.what());
        throw CLI::RuntimeError(1);
      }
    };
  };
  cmd->add_subcommand("info", "model, firmware, hardware and serial number")
      ->callback(action("info"));
  cmd->add_subcommand("health", "health status and error code")->callback(action("health"));
  auto* scan = cmd->add_subcommand("scan", "read revolutions; print, write CSV, plot PNG");
  scan->add_option("--count", o->count, "revolutions to read")->capture_default_str();
  scan->add_option("--out", o->out, "CSV: scan,angle_deg,range_m,quality");
  scan->add_option("--png", o->png, "a polar plot of the revolutions");
  scan->callback(action("scan"));
}
