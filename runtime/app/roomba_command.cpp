#include <cmath>
#include <cstdio>
#include <iostream>
#include <memory>
#include <string>
#include <thread>

#include "commands.hpp"
#include "floorcast/core/error.hpp"
#include "floorcast/core/units.hpp"
#include "floorcast/io/serial_port.hpp"
#include "floorcast/io/signals.hpp"
#include "floorcast/roomba/config.hpp"
#include "floorcast/roomba/driver.hpp"

namespace fc = floorcast;
namespace roomba = floorcast::roomba;

namespace {

struct RoombaOptions {
  std::string port, config;
  int baud = 0;  // 0: the configuration's (115200 without one)
  bool full = false;
  std::string timeout = "3s";
  std::string velocity = "0.2";
  std::string radius = "straight";
  std::string duration = "1s";
};

// "1s", "500ms", "1.5" (seconds) -> seconds.
double parse_seconds(const std::string& text, const char* what) {
  std::size_t used = 0;
  double v = 0;
  try {
    v = std::stod(text, &used);
  } catch (const std::exception&) {
    fc::core::fail(what, ": '", text, "' is not a duration (e.g. 1s, 500ms)");
  }
  const std::string unit = text.substr(used);
  if (unit == "ms")
    v /= 1000.0;
  else if (unit != "s" && !unit.empty())
    fc::core::fail(what, ": unit '", unit, "' is not s or ms");
  if (!std::isfinite(v) || v < 0 || v > 3600)
    fc::core::fail(what, ": ", text, " outside 0..3600 s");
  return v;
}

double parse_double(const std::string& text, const char* what) {
  std::size_t used = 0;
  double v = 0;
  try {
    v = std::stod(text, &used);
  } catch (const std::exception&) {
    used = 0;
  }
  if (used != text.size() || !std::isfinite(v))
    fc::core::fail(what, ": '", text, "' is not a number");
  return v;
}

const char* yes(bool b) { return b ? "yes" : "no"; }

class Session {
 public:
  explicit Session(const RoombaOptions& o) : o_(o) {
    // The robot's configuration file when given (docs/hardware.md "Configuration"): the
    // calibrated wheel constants make `status`'s odometry and `drive`'s speeds the robot's own.
    const roomba::RoombaConfig rc =
        o.config.empty() ? roomba::RoombaConfig{} : roomba::load_roomba_config(o.config);
    roomba::DriverConfig c = rc.driver;
    if (o.full) c.mode = roomba::Mode::full;
    const fc::io::SerialOptions serial{.baud = o.baud > 0 ? o.baud : rc.baud};
    driver_ = std::make_unique<roomba::Driver>(
        c, [this, serial] { return std::make_unique<fc::io::SerialPort>(o_.port, clock_, serial); },
        clock_,
        [](const roomba::DriverEvent& e) {
          using K = roomba::DriverEvent::Kind;
          if (e.kind == K::hazard_stop || e.kind == K::passive_drop || e.kind == K::low_battery ||
              e.kind == K::watchdog_stop || e.kind == K::port_closed || e.kind == K::stream_silent)
            std::fprintf(stderr, "roomba: %s%s%s\n", roomba::to_string(e.kind),
                         e.detail.empty() ? "" : ": ", e.detail.c_str());
        });
    const auto wait =
        std::chrono::milliseconds(std::lround(parse_seconds(o.timeout, "--timeout") * 1000));
    if (!driver_->wait_ready(wait)) {
      std::string last;
      for (const auto& e : driver_->events())
        if (!e.detail.empty()) last = std::string(roomba::to_string(e.kind)) + ": " + e.detail;
      fc::core::fail("roomba: no Open Interface in ", to_string(c.mode), " mode on ", o.port,
                     " within ", o.timeout, last.empty() ? "" : " (", last,
                     last.empty() ? "" : ")");
    }
  }
  roomba::Driver& driver() { return *driver_; }
  const fc::io::SteadyClock& clock() const { return clock_; }

 private:
  const RoombaOptions& o_;
  fc::io::SteadyClock clock_;
  std::unique_ptr<roomba::Driver> driver_;
};

void status(const RoombaOptions& o) {
  Session s(o);
  // One frame after ready, so every packet has a value.
  std::this_thread::sleep_for(std::chrono::milliseconds(40));
  const auto st = s.driver().poll();
  const auto raw = s.driver().sensors();
  const auto& h = st.hazards;
  std::printf("port: %s\nmode: %s\n", o.port.c_str(), roomba::to_string(roomba::Mode(st.oi_mode)));
  std::printf("battery: %.0f %% (%.0f / %.0f mAh), %.2f V, %.2f A, charging state %d\n",
              st.battery.fraction() * 100, st.battery.charge_mah, st.battery.capacity_mah,
              st.battery.voltage_v, st.battery.current_a, st.battery.charging_state);
  std::printf("bumps: left %s, right %s\n", yes(h.bump_left), yes(h.bump_right));
  std::printf("wheel drops: left %s, right %s\n", yes(h.wheel_drop_left), yes(h.wheel_drop_right));
  std::printf("cliffs: left %s, front left %s, front right %s, right %s\n", yes(h.cliff[0]),
              yes(h.cliff[1]), yes(h.cliff[2]), yes(h.cliff[3]));
  std::printf("virtual wall: %s\nlight bumper: 0x%02x\n", yes(h.virtual_wall), h.light_bumper);
  std::printf("encoders: left %u, right %u\n", unsigned(raw.left_encoder),
              unsigned(raw.right_encoder));
}

void drive(const RoombaOptions& o) {
  const double v = parse_double(o.velocity, "--velocity");
  if (std::abs(v) > 0.5) fc::core::fail("--velocity ", v, " m/s outside -0.5..0.5");
  const double b = roomba::WheelGeometry{}.wheel_base_m;
  fc::io::DriveCommand cmd{v, 0.0};
  if (o.radius == "ccw")
    cmd = {0.0, 2 * v / b};  // turn in place: v is each wheel's speed
  else if (o.radius == "cw")
    cmd = {0.0, -2 * v / b};
  else if (o.radius != "straight") {
    const double r = fc::core::parse_length_m(o.radius, "--radius");
    if (r == 0 || std::abs(r) > 2.0)
      fc::core::fail("--radius ", r, " m outside -2..2 (not 0; or straight, cw, ccw)");
    cmd.omega_radps = v / r;  // positive radius turns left (counter-clockwise), as in the OI
  }
  const double duration = parse_seconds(o.duration, "--for");
  fc::io::install_stop_signals();
  Session s(o);
  const auto start = s.clock().now();
  const auto end = start + fc::core::seconds(duration);
  while (s.clock().now() < end && !fc::io::stop_requested()) {
    s.driver().drive(cmd);  // well inside the watchdog
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
  s.driver().drive(fc::io::DriveCommand::stop());
  std::this_thread::sleep_for(std::chrono::milliseconds(100));
  const auto p = s.driver().poll().odometry;
  std::printf("odometry: x %.3f m, y %.3f m, theta %.1f deg\n", p.x, p.y, p.theta * 180 / M_PI);
  if (fc::io::stop_requested()) fc::core::fail("roomba drive: stopped by a signal");
}

void beep(const RoombaOptions& o) {
  Session s(o);
  const std::array<roomba::Note, 3> notes{roomba::Note{72, 8}, roomba::Note{76, 8},
                                          roomba::Note{79, 16}};
  s.driver().beep(notes);
  std::this_thread::sleep_for(std::chrono::milliseconds(600));  // the song lasts 0.5 s
}

}  // namespace

void floorcast::app::add_roomba_command(CLI::App& app) {
  auto o = std::make_shared<RoombaOptions>();
  auto* cmd =
      app.add_subcommand("roomba", "talk to the Roomba's Open Interface (docs/hardware.md)");
  cmd->add_option("--port", o->port, "serial port (e.g. /dev/roomba, /dev/ttyUSB0)")->required();
  cmd->add_option("--baud", o->baud, "115200 (500/600 series) or 57600 (400 series)");
  cmd->add_option("--config", o->config,
                  "the Roomba's configuration (YAML `roomba:` section, docs/hardware.md)");
  cmd->add_flag("--full", o->full,
                "Full mode instead of Safe (no cliff/wheel-drop stop by the Roomba)");
  cmd->add_option("--timeout", o->timeout, "how long to wait for the OI (default 3s)");
  cmd->require_subcommand(1);
  auto run = [o](void (*f)(const RoombaOptions&)) {
    return [o, f] {
      try {
        f(*o);
      } catch (const std::exception& e) {
        std::fprintf(stderr, "floorcast: %s\n", e.what());
        throw CLI::RuntimeError(1);
      }
    };
  };
  cmd->add_subcommand("status", "mode, battery, bumps, cliffs, encoder counts")
      ->callback(run(status));
  auto* dr = cmd->add_subcommand("drive", "drive for a while, then stop");
  dr->add_option("--velocity", o->velocity, "m/s, -0.5..0.5 (default 0.2)");
  dr->add_option("--radius", o->radius,
                 "straight, cw, ccw (in place) or a length (m unless suffixed: 50cm), + = left "
                 "(default straight)");
  dr->add_option("--for", o->duration, "how long, e.g. 1s, 500ms (default 1s)");
  dr->callback(run(drive));
  cmd->add_subcommand("beep", "play a short song (Song 140 + Play 141)")->callback(run(beep));
}
