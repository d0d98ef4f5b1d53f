#pragma once
// One file per map-tools subcommand, each adding itself to the app. The bodies parse options and
// call the library (floorcast/maptools/jobs.hpp); no logic lives here.
#include <CLI/CLI.hpp>

namespace floorcast {

void add_grid_command(CLI::App& app);
void add_polygons_command(CLI::App& app);
void add_fit_command(CLI::App& app);
void add_info_command(CLI::App& app);
#ifdef FLOORCAST_HAVE_FROM_LOG
void add_from_log_command(CLI::App& app);  // map-tools/src/from_log_command.cpp (MCL)
#endif

}  // namespace floorcast
