// `map-tools info`: validate and describe any artifact.
#include <memory>

#include "cli_util.hpp"
#include "commands.hpp"
#include "floorcast/artifacts/info.hpp"

namespace floorcast::maptools {

void add_info_command(CLI::App& app, std::ostream& out) {
  auto* cmd = app.add_subcommand(
      "info", "Validate an artifact (grid.h5, rays.h5, navmesh.h5) and print its metadata");
  auto file = std::make_shared<std::string>();
  cmd->add_option("FILE", *file, "artifact file")->required();
  cmd->callback([file, &out] {
    cli::guarded("info", {*file},
                 [&] { out << artifacts::describe_artifact(*file) << std::flush; });
  });
}

}  // namespace floorcast::maptools
