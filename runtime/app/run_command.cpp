// floorcast run (--bundle DIR | --floors DIR --building FILE) --roomba PORT
//               --lidar udp://ADDR:PORT|serial:PORT (--start M:x,y,theta | --global M | --resume)
//               [--goal N:x,y] [--http 127.0.0.1:8080] [--quiet] [--time-scale K] [--epoch-ns N]
//               [--state FILE] [--record FILE.flog] [--telemetry FILE.csv] [--estimate FILE.csv]
//               [--events FILE.csv] [--config FILE] [--set key=value]... [--exit-on-arrival]
// The robot: the Roomba driver, the LIDAR (UDP receiver or RPLIDAR driver), the cue player and
// the run's outputs around robot::Mission, which does the work (docs/running.md#floorcast-run).
// A device missing at the start is an error (exit 1); SIGINT/SIGTERM stop the robot, save the
// state and exit 0; any error stops the robot first.
#include <CLI/CLI.hpp>
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <memory>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "commands.hpp"
#include "floorcast/bundle/bundle.hpp"
#include "floorcast/console/server.hpp"
#include "floorcast/console/site.hpp"
#include "floorcast/core/error.hpp"
#include "floorcast/core/file_io.hpp"
#include "floorcast/core/parse.hpp"
#include "floorcast/io/serial_port.hpp"
#include "floorcast/io/signals.hpp"
#include "floorcast/lidar/driver.hpp"
#include "floorcast/lidar/udp_receiver.hpp"
#include "floorcast/logs/log.hpp"
#include "floorcast/manifest/building.hpp"
#include "floorcast/mcl/config.hpp"
#include "floorcast/nav/route.hpp"
#include "floorcast/robot/jukebox.hpp"
#include "floorcast/robot/mission.hpp"
#include "floorcast/robot/module_tables.hpp"
#include "floorcast/robot/run_csv.hpp"
#include "floorcast/robot/state_file.hpp"
#include "floorcast/robot/telemetry_csv.hpp"
#include "floorcast/roomba/config.hpp"
#include "floorcast/roomba/driver.hpp"

namespace fc = floorcast;

namespace floorcast::app {

// What the console serves: the building and where its modules' artifacts are.
struct RunSite {
  manifest::Building building;
  std::filesystem::path floors_dir;
};

namespace {

// A --start off the module's free space (a typo, another module's coordinates, a pose 40 m
// outside the map) is refused before any device is opened, naming the map's extent: otherwise the
// cloud is seeded in a wall and the robot turns on the spot to relocalize from nothing.
void check_start_on_free_space(const std::filesystem::path& floors, int module,
                               const core::Pose2& pose) {
  const auto table = artifacts::RayTable::open(robot::ModuleTables::floors_layout(floors)(module));
  const artifacts::RayTableView& view = table.view();
  const core::GridGeometry& g = view.geometry();
  const core::Vec2 o = g.origin_m();
  const std::ptrdiff_t cell = view.cell_of(pose.x, pose.y);
  if (cell < 0)
    core::fail("--start ", module, ":", pose.x, ",", pose.y, ": outside module ", module,
               "'s map, which covers x ", o.x, " .. ", o.x + g.width_m(), " m, y ", o.y, " .. ",
               o.y + g.height_m(), " m (use --global ", module, " when the start is unknown)");
  if (!view.was_cast(std::size_t(cell)))
    core::fail("--start ", module, ":", pose.x, ",", pose.y, ": not on module ", module,
               "'s free space (an occupied or unknown cell; use --global ", module,
               " when the start is unknown)");
}

struct RunArgs {
  std::string bundle, floors, building, roomba, lidar;
  std::string start, global, goal, http, sounds;
  bool resume = false, quiet = false, exit_on_arrival = false, http_allow_remote = false;
  double time_scale = 1.0;
  std::int64_t epoch_ns = -1;
  std::string state, record, telemetry, estimate, events, config, roomba_config;
  std::vector<std::string> sets;
};

// "M:rest" -> M and rest.
std::pair<int, std::string_view> split_module(const std::string& text, const char* what,
                                              const char* form) {
  const auto colon = text.find(':');
  if (colon == std::string::npos || colon == 0) core::fail(what, ": '", text, "': expected ", form);
  const double id = core::parse_number_list(std::string_view(text).substr(0, colon), what, 1, 1)[0];
  if (id != double(int(id)) || id < 0) core::fail(what, ": '", text, "': the module is not an id");
  return {int(id), std::string_view(text).substr(colon + 1)};
}

// The Jukebox (runtime/robot jukebox.hpp): the bundle's sounds, or those beside building.yaml
// (data/sounds), played through aplay, else spoken through espeak-ng; --quiet only logs.
std::unique_ptr<robot::CuePlayer> make_cue_player(const RunArgs& a,
                                                  const std::filesystem::path& sounds) {
  robot::JukeboxOptions o;
  o.sounds_dir = sounds;
  o.quiet = a.quiet;
  o.log = [](std::string_view line) {
    std::fprintf(stderr, "floorcast run: %.*s\n", int(line.size()), line.data());
  };
  return std::make_unique<robot::Jukebox>(std::move(o));
}

std::unique_ptr<io::ScanSource> open_lidar(const std::string& spec, const io::Clock& clock,
                                           std::unique_ptr<io::SerialPort>& port) {
  if (spec.rfind("udp://", 0) == 0) {
    lidar::ReceiverOptions o;
    o.bind = io::UdpEndpoint::parse(spec.substr(6));
    return std::make_unique<lidar::UdpScanReceiver>(clock, o);
  }
  if (spec.rfind("serial:", 0) == 0) {
    const std::string path = spec.substr(7);
    if (!std::filesystem::exists(path)) core::fail("--lidar ", spec, ": no such device");
    port = std::make_unique<io::SerialPort>(path, clock);
    lidar::DriverOptions d;
    io::SerialPort* p = port.get();
    d.set_dtr = [p](bool on) { p->set_dtr(on); };
    d.report = [](const std::string& s) {
      std::fprintf(stderr, "floorcast run: lidar: %s\n", s.c_str());
    };
    auto driver = std::make_unique<lidar::RplidarDriver>(*port, clock, d);
    driver->start_scan();  // a missing or silent device fails here, before the robot moves
    return driver;
  }
  core::fail("--lidar '", spec, "': expected udp://ADDR:PORT or serial:PORT");
}

void run(const RunArgs& a) {
  // Configuration first: a bad key fails before any device is touched.
  mcl::MclConfig mcl_config;
  if (!a.config.empty()) mcl_config = mcl::load_config_file(a.config);
  robot::MissionConfig mission_config;
  for (const auto& s : a.sets) {
    if (s.rfind("run.", 0) == 0)
      robot::apply_mission_override(mission_config, s);
    else
      mcl::apply_config_override(mcl_config, s);
  }
  // One LIDAR mount for the filter and the follower's avoidance (docs/frames.md).
  mission_config.follower.lidar_mount = {mcl_config.sensor.mount_x_m, mcl_config.sensor.mount_y_m,
                                         mcl_config.sensor.mount_yaw_rad};
  mcl_config.validate();
  mission_config.validate();

  // The site.
  RunSite site;
  std::filesystem::path building_file;
  if (!a.bundle.empty()) {
    if (!a.floors.empty() || !a.building.empty())
      core::fail("run: give --bundle or --floors with --building, not both");
    bundle::verify_bundle(a.bundle, bundle::Depth::Structure);
    site.floors_dir = std::filesystem::path(a.bundle) / "floors";
    building_file = std::filesystem::path(a.bundle) / "data" / "building.yaml";
  } else {
    if (a.floors.empty() || a.building.empty())
      core::fail("run: --bundle DIR, or --floors DIR with --building FILE, is required");
    site.floors_dir = a.floors;
    building_file = a.building;
  }
  site.building = manifest::load_building(building_file);
  // No output may replace an input of the run (the state file is both, by design).
  for (const auto& [out, option] : {std::pair{a.record, "--record"},
                                    {a.telemetry, "--telemetry"},
                                    {a.estimate, "--estimate"},
                                    {a.events, "--events"}})
    if (!out.empty())
      core::refuse_output_over_input(out, option,
                                     {building_file, a.config, a.roomba_config, a.state});
  nav::RouteOptions route_options;
  route_options.lift_ride_s_per_floor = mission_config.lift_ride_s_per_floor;
  const nav::RouteGraph graph =
      nav::RouteGraph::load(site.floors_dir, site.building, route_options);

  // The start.
  int start_module = -1;
  std::optional<core::Pose2> start_pose;
  std::optional<robot::RobotState> resumed;
  const int starts = int(!a.start.empty()) + int(!a.global.empty()) + int(a.resume);
  if (starts != 1) core::fail("run: give exactly one of --start, --global and --resume");
  if (!a.start.empty()) {
    const auto [m, rest] = split_module(a.start, "--start", "MODULE:x,y,theta (m, m, rad)");
    start_module = m;
    start_pose = core::parse_pose(rest, "--start");
  } else if (!a.global.empty()) {
    const double m = core::parse_number_list(a.global, "--global", 1, 1)[0];
    if (m != double(int(m)) || m < 0) core::fail("--global '", a.global, "': not a module id");
    start_module = int(m);
  } else {
    if (a.state.empty()) core::fail("run: --resume needs --state FILE");
    resumed = robot::read_state_file(a.state);
    start_module = resumed->module;
  }
  site.building.module(start_module);  // throws naming an unknown module
  if (start_pose) check_start_on_free_space(site.floors_dir, start_module, *start_pose);
  std::optional<nav::ModulePoint> goal;
  if (!a.goal.empty()) {
    const auto [m, rest] = split_module(a.goal, "--goal", "MODULE:x,y (m)");
    site.building.module(m);
    goal = nav::ModulePoint{m, core::parse_point(rest, "--goal")};
  }

  // One time base with the simulator (issue 12's contract).
  std::optional<io::SteadyClock> clock_storage;
  if (a.epoch_ns >= 0)
    clock_storage.emplace(
        a.time_scale, std::chrono::steady_clock::time_point(std::chrono::nanoseconds(a.epoch_ns)));
  else
    clock_storage.emplace(a.time_scale);
  const io::SteadyClock& clock = *clock_storage;
  io::install_stop_signals();

  // The devices: each must answer before the robot moves.
  if (!std::filesystem::exists(a.roomba)) core::fail("--roomba ", a.roomba, ": no such device");
  const roomba::RoombaConfig roomba_config = a.roomba_config.empty()
                                                 ? roomba::RoombaConfig{}
                                                 : roomba::load_roomba_config(a.roomba_config);
  const io::SerialOptions serial{.baud = roomba_config.baud};
  roomba::Driver base(
      roomba_config.driver,
      [&a, &clock, serial] { return std::make_unique<io::SerialPort>(a.roomba, clock, serial); },
      clock,
      [](const roomba::DriverEvent& e) {
        using K = roomba::DriverEvent::Kind;
        if (e.kind == K::hazard_stop || e.kind == K::passive_drop || e.kind == K::low_battery ||
            e.kind == K::port_closed || e.kind == K::stream_silent || e.kind == K::mode_confirmed)
          std::fprintf(stderr, "floorcast run: roomba: %s%s%s\n", roomba::to_string(e.kind),
                       e.detail.empty() ? "" : ": ", e.detail.c_str());
      });
  if (!base.wait_ready(std::chrono::milliseconds(5000)))
    core::fail("--roomba ", a.roomba, ": no Open Interface answered within 5 s");
  std::unique_ptr<io::SerialPort> lidar_port;
  const std::unique_ptr<io::ScanSource> scans = open_lidar(a.lidar, clock, lidar_port);

  // Outputs.
  robot::StatusBoard board;
  const std::filesystem::path sounds = !a.sounds.empty() ? std::filesystem::path(a.sounds)
                                       : !a.bundle.empty()
                                           ? std::filesystem::path(a.bundle) / "sounds"
                                           : building_file.parent_path() / "sounds";
  const std::unique_ptr<robot::CuePlayer> cues = make_cue_player(a, sounds);
  std::optional<robot::TelemetryCsv> telemetry;
  if (!a.telemetry.empty()) telemetry.emplace(a.telemetry);
  std::optional<robot::EstimateCsv> estimate;
  std::optional<robot::EventCsv> events;
  std::optional<logs::LogFileWriter> record;
  if (!a.estimate.empty()) estimate.emplace(a.estimate);
  if (!a.events.empty()) events.emplace(a.events);
  if (!a.record.empty()) record.emplace(a.record);
  std::unique_ptr<console::Server> console;
  if (!a.http.empty()) {
    console = console::start(board,
                             a.bundle.empty() ? console::Site::load(site.floors_dir, site.building)
                                              : console::Site::load_bundle(a.bundle),
                             a.http, a.http_allow_remote);
    std::fprintf(stderr, "floorcast run: console at %s\n", console->url().c_str());
  }

  robot::ModuleTables tables(robot::ModuleTables::floors_layout(site.floors_dir), mcl_config,
                             mission_config.scan_bins);
  robot::Mission mission(
      robot::MissionParts{clock, *scans, base, base, *cues, board,
                          telemetry ? &*telemetry : nullptr, estimate ? &*estimate : nullptr,
                          events ? &*events : nullptr, record ? &record->records() : nullptr,
                          a.state},
      site.building, graph, tables, mission_config);
  auto commit = [&] {
    if (estimate) estimate->commit();
    if (events) events->commit();
    if (record) record->commit();
    if (telemetry) telemetry->close();
  };
  try {
    if (start_pose)
      mission.start_at(start_module, *start_pose);
    else if (resumed)
      mission.resume_from(*resumed);
    else
      mission.start_global(start_module);
    if (goal) mission.set_goal(*goal);
    mission.run(io::stop_flag(), a.exit_on_arrival);
  } catch (...) {
    try {
      mission.shutdown();  // stops the robot (again) and saves the state
      commit();
    } catch (const std::exception& e) {
      std::fprintf(stderr, "floorcast run: while stopping: %s\n", e.what());
    }
    throw;
  }
  mission.shutdown();
  commit();
  const auto& st = mission.stats();
  std::fprintf(
      stderr,
      "floorcast run: %s after %llu cycles (%llu scans, %llu updates, %llu lost, "
      "%llu doors, %llu lifts), slowest cycle %.1f ms, beams through walls at most %.0f %%\n",
      robot::to_string(mission.state()), static_cast<unsigned long long>(st.cycles),
      static_cast<unsigned long long>(st.scans), static_cast<unsigned long long>(st.updates),
      static_cast<unsigned long long>(st.lost_events), static_cast<unsigned long long>(st.portals),
      static_cast<unsigned long long>(st.lifts), st.max_cycle_ms, 100 * st.max_through_share);
}

}  // namespace

void add_run_command(CLI::App& app) {
  auto* cmd =
      app.add_subcommand("run", "drive the robot: localize, plan, follow (docs/running.md)");
  auto a = std::make_shared<RunArgs>();
  cmd->add_option("--bundle", a->bundle, "a deployed bundle (its structure is verified)");
  cmd->add_option("--floors", a->floors, "a `make floors` directory (with --building)");
  cmd->add_option("--building", a->building, "its building.yaml");
  cmd->add_option("--roomba", a->roomba, "the Roomba's serial port (e.g. /dev/roomba)")->required();
  cmd->add_option("--lidar", a->lidar, "udp://ADDR:PORT (lidar-bridge) or serial:PORT (RPLIDAR)")
      ->required();
  cmd->add_option("--start", a->start,
                  "start pose MODULE:x,y,theta (m, m, rad unless suffixed: 0:20m,10m,90deg)");
  cmd->add_option("--global", a->global, "global localization in MODULE");
  cmd->add_flag("--resume", a->resume, "start from the --state file");
  cmd->add_option("--goal", a->goal, "goal MODULE:x,y (m unless suffixed), planned once localized");
  cmd->add_option("--http", a->http, "serve the browser console on ADDR:PORT (loopback)");
  cmd->add_flag("--http-allow-remote", a->http_allow_remote,
                "let --http bind a non-loopback address (the console has no authentication)");
  cmd->add_option("--sounds", a->sounds,
                  "the cues' WAV files (default: the bundle's sounds/, or beside building.yaml)");
  cmd->add_flag("--quiet", a->quiet, "no audio cues");
  cmd->add_option("--time-scale", a->time_scale, "run the clock K times real time (simulation)")
      ->capture_default_str();
  cmd->add_option("--epoch-ns", a->epoch_ns,
                  "the clock's epoch (steady_clock ns, from floorcast-sim's ready file)");
  cmd->add_option("--state", a->state, "state file: written every 2 s and on exit");
  cmd->add_option("--record", a->record, "record odometry, scans, estimates, commands (.flog)");
  cmd->add_option("--telemetry", a->telemetry, "per-cycle stage times (CSV)");
  cmd->add_option("--estimate", a->estimate, "t,module,x,y,theta per cycle (CSV)");
  cmd->add_option("--events", a->events, "t,kind,detail per event (CSV)");
  cmd->add_option("--config", a->config, "MCL configuration (YAML; docs/mcl.md)");
  cmd->add_option("--roomba-config", a->roomba_config,
                  "the Roomba's constants, limits and timeouts (YAML; docs/hardware.md)");
  cmd->add_option("--set", a->sets,
                  "override one parameter: section.key=value (MCL) or run.key=value (repeatable)");
  cmd->add_flag("--exit-on-arrival", a->exit_on_arrival, "exit 0 once arrived at the goal");
  cmd->callback([a] { run(*a); });
}

}  // namespace floorcast::app
