#include "floorcast/app/cli.hpp"

#include <CLI/CLI.hpp>
#include <cstdio>
#include <exception>
#include <string>

#include "commands.hpp"
#include "floorcast/core/version.hpp"

namespace floorcast::app {

int run_cli(int argc, const char* const* argv) {
  CLI::App app{"floorcast runtime: Monte Carlo Localization over a ray table"};
  app.set_version_flag("--version", std::string("floorcast ") + core::kVersion);
  app.require_subcommand(1);
  add_replay_command(app);
  add_noisy_log_command(app);
  add_eval_command(app);
  add_calibrate_sensor_command(app);
  add_verify_bundle_command(app);
  add_roomba_command(app);
  add_lidar_command(app);
  add_ports_command(app);
  add_plan_command(app);
  add_telemetry_command(app);
  add_score_command(app);
  add_run_command(app);
  add_service_command(app);
  add_follow_sim_command(app);
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return app.exit(e);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "floorcast: %s\n", e.what());
    return 1;
  }
  return 0;
}

}  // namespace floorcast::app
