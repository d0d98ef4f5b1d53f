// map-tools: CAD prints -> occupancy grids, polyline CSVs -> navigation meshes, artifact info.
#include <CLI/CLI.hpp>
#include <exception>
#include <iostream>

#include "commands.hpp"
#include "floorcast/core/error.hpp"
#include "floorcast/core/version.hpp"

int main(int argc, char** argv) {
  CLI::App app{"map-tools: prepare floorcast maps (docs/map-preparation.md)", "map-tools"};
  app.set_version_flag("--version", floorcast::kVersion);
  app.require_subcommand(1);
  floorcast::add_grid_command(app);
  floorcast::add_polygons_command(app);
  floorcast::add_fit_command(app);
  floorcast::add_info_command(app);
#ifdef FLOORCAST_HAVE_FROM_LOG
  floorcast::add_from_log_command(app);
#endif
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return app.exit(e);
  } catch (const std::exception& e) {
    std::cerr << "map-tools: " << e.what() << "\n";
    return 1;
  }
  return 0;
}
