#pragma once
// The subcommands of `floorcast`, one file each (<name>_command.cpp). A command registers its
// options and a callback that does the work through the libraries and prints the result;
// errors are thrown (floorcast::core::Error) and reported by run_cli. A new subcommand is a new
// file, its line here and its line in cli.cpp.
#include <CLI/CLI.hpp>

namespace floorcast::app {

void add_replay_command(CLI::App& app);
void add_noisy_log_command(CLI::App& app);  // floorcast noisy-log --log IN --out OUT
void add_eval_command(CLI::App& app);
void add_calibrate_sensor_command(CLI::App& app);
void add_verify_bundle_command(CLI::App& app);
void add_roomba_command(CLI::App& app);      // floorcast roomba --port P status|drive|beep
void add_lidar_command(CLI::App& app);       // floorcast lidar --port P | --udp A info|health|scan
void add_ports_command(CLI::App& app);       // floorcast ports [PORT ...]
void add_plan_command(CLI::App& app);        // floorcast plan --from M:x,y --to N:x,y
void add_telemetry_command(CLI::App& app);   // floorcast telemetry run.csv [--png cycle.png]
void add_score_command(CLI::App& app);       // floorcast score --truth T --estimate E ... --out DIR
void add_run_command(CLI::App& app);         // floorcast run: the robot (docs/running.md)
void add_service_command(CLI::App& app);     // floorcast service: run with robot.yaml's options
void add_roomba_command(CLI::App& app);      // floorcast roomba --port P status|drive|beep
void add_lidar_command(CLI::App& app);       // floorcast lidar --port P | --udp A info|health|scan
void add_ports_command(CLI::App& app);       // floorcast ports [PORT ...]
void add_plan_command(CLI::App& app);        // floorcast plan --from M:x,y --to N:x,y
void add_follow_sim_command(CLI::App& app);  // floorcast follow-sim --module M --from --to

}  // namespace floorcast::app
