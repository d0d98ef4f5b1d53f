#pragma once
// Internal: one file per map-tools subcommand, each adding itself to the app (src/cli.cpp). The
// bodies parse options and call the library (floorcast/maptools/jobs.hpp); no logic lives here.
// Summaries go to `out`.
#include <CLI/CLI.hpp>
#include <ostream>

namespace floorcast::maptools {

void add_grid_command(CLI::App& app, std::ostream& out);      // grid_command.cpp
void add_polygons_command(CLI::App& app, std::ostream& out);  // polygons_command.cpp
void add_fit_command(CLI::App& app, std::ostream& out);       // fit_command.cpp
void add_info_command(CLI::App& app, std::ostream& out);      // info_command.cpp
void add_layers_command(CLI::App& app, std::ostream& out);    // layers_command.cpp
void add_from_log_command(CLI::App& app, std::ostream& out);  // from_log_command.cpp

}  // namespace floorcast::maptools
