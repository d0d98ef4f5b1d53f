#include "floorcast/maptools/cli.hpp"

#include <CLI/CLI.hpp>
#include <exception>

#include "commands.hpp"
#include "dxf_command.hpp"
#include "floorcast/core/version.hpp"

namespace floorcast::maptools {

int run_cli(int argc, const char* const* argv, std::ostream& out, std::ostream& err) {
  CLI::App app{"map-tools: prepare floorcast maps (docs/map-preparation.md)", "map-tools"};
  app.set_version_flag("--version", core::kVersion);
  app.require_subcommand(1);
  add_grid_command(app, out);
  add_polygons_command(app, out);
  add_fit_command(app, out);
  add_info_command(app, out);
  add_from_log_command(app, out);
  add_layers_command(app, out);
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return app.exit(e, out, err);
  } catch (const std::exception& e) {
    err << "map-tools: " << e.what() << "\n";
    return 1;
  }
  return 0;
}

}  // namespace floorcast::maptools
