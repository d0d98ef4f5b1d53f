// floorcast-sim's command line (docs/simulator.md "Options"; the contract of issue 12): parses
// and checks the options, resolves --bundle, runs run_simulator() until SIGINT/SIGTERM or
// --duration. Errors: one line "floorcast-sim: message", exit 1.
#include <CLI/CLI.hpp>
#include <cstdio>
#include <filesystem>
#include <string>

#include "floorcast/bundle/bundle.hpp"
#include "floorcast/core/version.hpp"
#include "floorcast/io/signals.hpp"
#include "floorcast/sim_world/simulator.hpp"

namespace floorcast::sim_world {

int run_cli(int argc, char** argv) {
  CLI::App app{"floorcast-sim: the world simulator (a Roomba and an RPLIDAR in the building)"};
  app.set_version_flag("--version", std::string("floorcast-sim ") + core::kVersion);
  std::string bundle, floors, building, start, lidar = "udp:127.0.0.1:5555", kidnap, silent, drop,
                                               out, ready;
  double duration = 0;
  SimulatorOptions o;
  app.add_option("--bundle", bundle, "a `make bundle` directory (its structure is verified)");
  app.add_option("--floors", floors, "a `make floors` output directory (with --building)");
  app.add_option("--building", building, "its building.yaml (with --floors)");
  app.add_option("--start", start,
                 "the robot's true start, MODULE:x,y,theta (m, m, rad unless suffixed)")
      ->required();
  app.add_option("--time-scale", o.time_scale, "run K times faster than real time")
      ->capture_default_str();
  app.add_option("--seed", o.world.seed, "seed of every random draw (slip, noise, people)")
      ->capture_default_str();
  app.add_option("--out", out, "write truth.csv, wheels.csv, events.csv, truth-NN.png here");
  app.add_option("--lidar", lidar, "udp:HOST:PORT (the bridge in-process) or serial (a pty)")
      ->capture_default_str();
  app.add_option("--roomba-link", o.roomba_link,
                 "a symlink to the Roomba's pty (kept across drops)");
  app.add_option("--people", o.world.people_per_module, "people walking in every module")
      ->capture_default_str();
  app.add_option("--kidnap", kidnap, "T:MODULE:x,y,theta: move the robot there at T seconds");
  app.add_option("--lidar-silent", silent, "T:D: no LIDAR revolutions from T for D seconds");
  app.add_option("--roomba-drop", drop, "T:D: the Roomba's port vanishes at T for D seconds");
  app.add_option("--lift-wait", o.world.lift_wait_s,
                 "seconds the car takes to come after the robot stops at its door")
      ->capture_default_str();
  app.add_option("--lift-ride", o.world.lift_ride_s_per_floor, "seconds of lift ride per floor")
      ->capture_default_str();
  app.add_option("--ready", ready, "write roomba=, lidar_*=, epoch_ns=, time_scale=, pid= here");
  app.add_option("--duration", duration, "stop after this many seconds of simulated time");
  app.add_option("--slip", o.world.slip_sigma, "wheel slip sigma (fraction, per wheel)")
      ->capture_default_str();
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return app.exit(e);
  }
  io::install_stop_signals();
  try {
    if (!bundle.empty()) {
      if (!floors.empty() || !building.empty())
        core::fail("--bundle excludes --floors and --building");
      bundle::verify_bundle(bundle, bundle::Depth::Structure);
      o.floors_dir = std::filesystem::path(bundle) / "floors";
      o.building_file = std::filesystem::path(bundle) / "data" / "building.yaml";
    } else {
      if (floors.empty() || building.empty())
        core::fail("give --bundle DIR, or --floors DIR and --building FILE");
      o.floors_dir = floors;
      o.building_file = building;
    }
    o.start = parse_module_pose(start, "--start");
    parse_lidar(lidar, o);
    if (!kidnap.empty()) o.kidnap = parse_kidnap(kidnap);
    if (!silent.empty()) o.lidar_silent = parse_window(silent, "--lidar-silent");
    if (!drop.empty()) o.roomba_drop = parse_window(drop, "--roomba-drop");
    if (!out.empty()) o.out_dir = out;
    if (!ready.empty()) o.ready_file = ready;
    if (app.count("--duration")) o.duration_s = duration;
    o.lidar_device.seed = o.world.seed;
    const auto summary = run_simulator(o, io::stop_flag(), [](const std::string& s) {
      std::fprintf(stderr, "floorcast-sim: %s\n", s.c_str());
    });
    if (!o.roomba_link.empty() && std::filesystem::is_symlink(o.roomba_link))
      std::filesystem::remove(o.roomba_link);
    std::fprintf(stderr,
                 "floorcast-sim: %.1f s simulated in %llu steps (%llu late), %llu LIDAR "
                 "revolutions, %llu scans bridged\n",
                 summary.sim_seconds, static_cast<unsigned long long>(summary.steps),
                 static_cast<unsigned long long>(summary.late_steps),
                 static_cast<unsigned long long>(summary.revolutions),
                 static_cast<unsigned long long>(summary.bridge_scans));
  } catch (const std::exception& e) {
    std::fprintf(stderr, "floorcast-sim: %s\n", e.what());
    return 1;
  }
  return 0;
}

}  // namespace floorcast::sim_world
