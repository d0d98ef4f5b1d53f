#include "floorcast/sim_world/simulator.hpp"

#include <unistd.h>

#include <cmath>
#include <cstdio>
#include <map>
#include <memory>
#include <thread>

#include "floorcast/core/atomic_file.hpp"
#include "floorcast/core/error.hpp"
#include "floorcast/core/parse.hpp"
#include "floorcast/io/serial_port.hpp"
#include "floorcast/lidar/bridge.hpp"
#include "floorcast/lidar/driver.hpp"
#include "floorcast/sim_roomba/pty_server.hpp"
#include "floorcast/sim_rplidar/pty_server.hpp"
#include "floorcast/sim_world/outputs.hpp"

namespace floorcast::sim_world {

namespace {

std::string fmt(double v, int decimals = 4) {
  char b[40];
  std::snprintf(b, sizeof b, "%.*f", decimals, v);
  return b;
}

bool is_loopback(const io::UdpEndpoint& e) { return (e.address >> 24) == 127; }

// The real bridge (lidar-bridge's code) on the simulator's pty: the RPLIDAR protocol's bytes
// in, the UDP scan datagrams out. A driver error (the device reset, the port replaced) ends one
// run_bridge(); the loop opens the port again, as a restarted lidar-bridge would.
void bridge_loop(std::string port, const io::Clock& clock, io::UdpEndpoint to,
                 const std::atomic<bool>& stop, std::atomic<std::uint64_t>& scans,
                 const std::function<void(const std::string&)>& log) {
  while (!stop.load()) {
    try {
      io::SerialPort tty(port, clock);
      lidar::DriverOptions dopt;
      dopt.report = [&log](const std::string& s) { log("lidar bridge: " + s); };
      lidar::RplidarDriver driver(tty, clock, dopt);
      io::UdpSocket socket(is_loopback(to) ? io::UdpEndpoint::loopback(0) : io::UdpEndpoint{0, 0});
      lidar::BridgeOptions bopt;
      bopt.to = to;
      bopt.poll = std::chrono::milliseconds(100);
      lidar::run_bridge(driver, socket, clock, bopt, stop, [&](const io::Scan&) { ++scans; });
    } catch (const std::exception& e) {
      if (stop.load()) break;
      log(std::string("lidar bridge: ") + e.what() + "; opening the port again");
      std::this_thread::sleep_for(std::chrono::milliseconds(100));
    }
  }
}

void write_ready(const std::filesystem::path& file, const std::vector<std::string>& lines) {
  std::string text;
  for (const auto& l : lines) text += l + '\n';
  core::write_file_atomically(file, text);
}

}  // namespace

sim_rplidar::SimOptions SimulatorOptions::default_lidar() {
  sim_rplidar::SimOptions o;
  o.scan_hz = 10.0;
  o.nodes_per_revolution = 360;
  o.noise_sigma_m = 0.01;
  o.no_return_probability = 0.01;
  o.limit_to_line_rate = false;  // a pty has no baud rate (simulator.hpp in sim_rplidar)
  return o;
}

void SimulatorOptions::validate() const {
  if (!(time_scale > 0 && time_scale <= 1000))
    core::fail("--time-scale ", time_scale, " (expected 0 < K <= 1000)");
  if (duration_s && !(*duration_s > 0 && std::isfinite(*duration_s)))
    core::fail("--duration ", *duration_s, " s (expected > 0)");
  world.validate();
  lidar_device.validate();
  if (lidar == LidarLink::Udp && lidar_to.port == 0)
    core::fail("--lidar udp:HOST:PORT: the port is 0");
  if (out_dir && !std::filesystem::is_directory(*out_dir))
    core::fail("--out ", out_dir->string(), ": not a directory");
}

Window parse_window(std::string_view text, std::string_view what) {
  const auto colon = text.find(':');
  if (colon == std::string_view::npos)
    core::fail(what, " '", text, "': expected T:DURATION in seconds (e.g. 20:5)");
  const double t = core::parse_number_list(text.substr(0, colon), what, 1, 1)[0];
  const double d = core::parse_number_list(text.substr(colon + 1), what, 1, 1)[0];
  if (!(t >= 0)) core::fail(what, " '", text, "': the time ", t, " s is negative");
  if (!(d > 0)) core::fail(what, " '", text, "': the duration ", d, " s is not positive");
  return {t, d};
}

ModulePose parse_module_pose(std::string_view text, std::string_view what) {
  const auto colon = text.find(':');
  if (colon == std::string_view::npos || colon == 0)
    core::fail(what, " '", text, "': expected MODULE:x,y,theta (metres, radians; e.g. 0:20,10,0)");
  const double id = core::parse_number_list(text.substr(0, colon), what, 1, 1)[0];
  if (id != std::floor(id) || id < 0 || id > 1e6)
    core::fail(what, " '", text, "': the module is not an id");
  return {int(id), core::parse_pose(text.substr(colon + 1), what)};
}

Kidnap parse_kidnap(std::string_view text) {
  const auto colon = text.find(':');
  if (colon == std::string_view::npos)
    core::fail("--kidnap '", text, "': expected T:MODULE:x,y,theta (seconds; metres, radians)");
  const double t = core::parse_number_list(text.substr(0, colon), "--kidnap", 1, 1)[0];
  if (!(t >= 0)) core::fail("--kidnap '", text, "': the time ", t, " s is negative");
  return {t, parse_module_pose(text.substr(colon + 1), "--kidnap")};
}

void parse_lidar(std::string_view text, SimulatorOptions& into) {
  if (text == "serial") {
    into.lidar = LidarLink::Serial;
    return;
  }
  if (text.substr(0, 4) != "udp:")
    core::fail("--lidar '", text, "': expected udp:HOST:PORT or serial");
  into.lidar = LidarLink::Udp;
  into.lidar_to = io::UdpEndpoint::parse(text.substr(4));
  if (into.lidar_to.port == 0) core::fail("--lidar '", text, "': the port is missing or 0");
}

SimulatorSummary run_simulator(const SimulatorOptions& o, const std::atomic<bool>& stop,
                               const std::function<void(const std::string&)>& log_to) {
  const std::function<void(const std::string&)> log = log_to ? log_to : [](const std::string&) {};
  o.validate();
  const BuildingMap map = BuildingMap::load(o.floors_dir, o.building_file);
  World world(map, o.world, o.start);
  if (o.kidnap) {
    (void)map.module(o.kidnap->to.module);
    const double r = map.robot_radius_m();
    if (world.clearance(o.kidnap->to.module, o.kidnap->to.pose.position(), r + 0.05) < r)
      core::fail("--kidnap: ", o.kidnap->to.module, ":", o.kidnap->to.pose.x, ",",
                 o.kidnap->to.pose.y, " is in a wall");
  }

  // Outputs first: a bad --out fails before any device exists.
  std::unique_ptr<CsvLog> truth, wheels, events;
  if (o.out_dir) {
    truth = std::make_unique<CsvLog>(*o.out_dir / "truth.csv", "t,module,x,y,theta");
    wheels = std::make_unique<CsvLog>(*o.out_dir / "wheels.csv", "t,left_mps,right_mps");
    events = std::make_unique<CsvLog>(*o.out_dir / "events.csv", "t,kind,detail");
  }
  std::map<int, std::vector<core::Vec2>> tracks, bump_points;

  const io::SteadyClock clock(o.time_scale);
  sim_roomba::PtyServer roomba(clock, o.roomba_link, o.world.wheels);
  const LidarView view(world, o.lidar_device.max_range_m);
  sim_rplidar::PtyServer lidar(clock, view, core::Pose2{}, o.lidar_device);
  std::atomic<bool> bridge_stop{false};
  std::atomic<std::uint64_t> bridge_scans{0};
  std::thread bridge;
  if (o.lidar == LidarLink::Udp)
    bridge = std::thread(bridge_loop, lidar.port(), std::cref(clock), o.lidar_to,
                         std::cref(bridge_stop), std::ref(bridge_scans), std::cref(log));
  // The bridge's thread ends before anything it reads does, on every way out.
  struct JoinBridge {
    std::atomic<bool>& stop;
    std::thread& thread;
    ~JoinBridge() { join(); }
    void join() {
      stop = true;
      if (thread.joinable()) thread.join();
    }
  } join_bridge{bridge_stop, bridge};

  if (o.ready_file) {
    std::vector<std::string> lines{"roomba=" + roomba.port()};
    if (o.lidar == LidarLink::Serial)
      lines.push_back("lidar_serial=" + lidar.port());
    else
      lines.push_back("lidar_udp=" + o.lidar_to.to_string());
    lines.push_back("epoch_ns=" +
                    std::to_string(std::chrono::duration_cast<std::chrono::nanoseconds>(
                                       clock.epoch().time_since_epoch())
                                       .count()));
    lines.push_back("time_scale=" + core::str_cat(o.time_scale));
    lines.push_back("pid=" + std::to_string(::getpid()));
    write_ready(*o.ready_file, lines);
  }
  log("serving the Roomba on " + roomba.port() + ", the RPLIDAR " +
      (o.lidar == LidarLink::Serial ? "on " + lidar.port() : "to udp " + o.lidar_to.to_string()));

  auto event = [&](core::TimePoint t, const std::string& kind, const std::string& detail) {
    if (events) events->row(fmt(core::to_seconds(t)) + "," + kind + "," + detail);
    log(fmt(core::to_seconds(t), 3) + " s: " + kind + (detail.empty() ? "" : " " + detail));
  };

  SimulatorSummary summary;
  const core::Duration step = o.world.step;
  core::TimePoint t{};
  core::TimePoint next_truth{}, next_flush = t + core::seconds(1.0);
  bool kidnapped = false, silent = false, silent_done = false, dropped = false, drop_done = false;
  double last_l = std::nan(""), last_r = std::nan("");
  const auto at = [](double s) { return core::TimePoint(core::seconds(s)); };
  const auto record_truth = [&](core::TimePoint now) {
    next_truth += o.truth_period;
    const ModulePose rp = world.robot();
    if (truth)
      truth->row(fmt(core::to_seconds(now)) + "," + std::to_string(rp.module) + "," +
                 fmt(rp.pose.x) + "," + fmt(rp.pose.y) + "," + fmt(rp.pose.theta, 5));
    auto& track = tracks[rp.module];
    if (track.empty() || core::norm(track.back() - rp.pose.position()) > 0.01)
      track.push_back(rp.pose.position());
  };
  record_truth(t);  // the start, at t = 0
  while (!stop.load() && !(o.duration_s && t >= at(*o.duration_s))) {
    io::sleep_until(clock, t + step);
    const core::TimePoint now = clock.now();
    if (now - t > 5 * step) ++summary.late_steps;
    while (t + step <= now && !(o.duration_s && t >= at(*o.duration_s))) {
      t += step;
      ++summary.steps;
      // The OI's lock only for the copies: its pty thread must keep its 15 ms frames.
      const auto [l, r] = roomba.with_device([](const sim_roomba::OiDevice& d) {
        return std::pair{d.left_mps(), d.right_mps()};
      });
      world.step(t, l, r);
      const auto [el, er] = world.encoder_travel_m();
      const auto [bl, br] = world.bumps();
      roomba.with_device([&](sim_roomba::OiDevice& d) {
        d.set_wheel_travel(el, er);
        d.set_bumps(bl, br);
      });
      if (l != last_l || r != last_r) {
        if (wheels) wheels->row(fmt(core::to_seconds(t)) + "," + fmt(l) + "," + fmt(r));
        last_l = l;
        last_r = r;
      }
      if (o.kidnap && !kidnapped && t >= at(o.kidnap->t_s)) {
        kidnapped = true;
        world.kidnap(t, o.kidnap->to);
      }
      if (o.lidar_silent && !silent && !silent_done && t >= at(o.lidar_silent->t_s)) {
        silent = true;
        lidar.simulator().set_silent(true);
        event(t, "lidar_silent", fmt(o.lidar_silent->duration_s, 3));
      }
      if (silent && t >= at(o.lidar_silent->t_s + o.lidar_silent->duration_s)) {
        silent = false;
        silent_done = true;
        lidar.simulator().set_silent(false);
        event(t, "lidar_back", "");
      }
      if (o.roomba_drop && !dropped && !drop_done && t >= at(o.roomba_drop->t_s)) {
        dropped = true;
        roomba.kill_port(core::seconds(o.roomba_drop->duration_s));
        event(t, "roomba_drop", fmt(o.roomba_drop->duration_s, 3));
      }
      if (dropped && t >= at(o.roomba_drop->t_s + o.roomba_drop->duration_s)) {
        dropped = false;
        drop_done = true;
        event(t, "roomba_back", "");
      }
      for (const auto& e : world.take_events()) {
        event(e.t, e.kind, e.detail);
        if (e.kind == "bump") {
          const auto rp = world.robot();
          bump_points[rp.module].push_back(rp.pose.position());
        }
      }
      if (t >= next_truth) record_truth(t);
      if (t >= next_flush) {
        next_flush += core::seconds(1.0);
        for (CsvLog* f : {truth.get(), wheels.get(), events.get()})
          if (f) f->flush();
      }
    }
  }
  summary.sim_seconds = core::to_seconds(t);

  join_bridge.join();
  summary.bridge_scans = bridge_scans.load();
  summary.revolutions = lidar.simulator().stats().revolutions;
  lidar.close_port();
  if (truth) {
    truth->commit();
    wheels->commit();
    events->commit();
    for (const auto& [module, track] : tracks) {
      char name[32];
      std::snprintf(name, sizeof name, "truth-%02d.png", module);
      draw_truth(map.module(module), track, bump_points[module], *o.out_dir / name);
    }
  }
  return summary;
}

}  // namespace floorcast::sim_world
