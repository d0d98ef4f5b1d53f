// floorcast telemetry run.csv [--png cycle.png]
// Thin: reads `floorcast run --telemetry`'s CSV (floorcast::report), prints p50/p90/p99/max per
// stage and the cycle rate, and draws the five cycle-time plots. docs/formats.md#telemetry-csv.
#include <iostream>
#include <memory>
#include <string>

#include "commands.hpp"
#include "floorcast/core/file_io.hpp"
#include "floorcast/report/telemetry.hpp"

namespace fc = floorcast;

void floorcast::app::add_telemetry_command(CLI::App& app) {
  struct Options {
    std::string csv, png;
  };
  auto o = std::make_shared<Options>();
  auto* cmd = app.add_subcommand(
      "telemetry", "cycle-time statistics (and plots) of a `floorcast run --telemetry` CSV");
  cmd->add_option("csv", o->csv, "the telemetry CSV")->required();
  cmd->add_option("--png", o->png, "draw the five stage plots (ms against t) into this PNG");
  cmd->callback([o] {
    if (!o->png.empty()) fc::core::refuse_output_over_input(o->png, "--png", {o->csv});
    const auto rows = fc::report::read_telemetry(o->csv);
    fc::report::print_telemetry_stats(std::cout, fc::report::telemetry_stats(rows));
    if (!o->png.empty()) {
      fc::report::plot_telemetry(rows, o->png);
      std::cout << "wrote " << o->png << "\n";
    }
  });
}
