// `map-tools fit`: a polyline CSV -> fitted, repaired rings as a keyed CSV in metres.
#include <memory>

#include "cli_util.hpp"
#include "commands.hpp"
#include "fit_options.hpp"
#include "floorcast/maptools/jobs.hpp"

namespace floorcast::maptools {
namespace {

struct FitCommandArgs {
  std::string walls, out;
  cli::FitArgs fit;
};

}  // namespace

void add_fit_command(CLI::App& app, std::ostream& out) {
  auto* cmd = app.add_subcommand(
      "fit", "Polyline CSV -> fitted, repaired rings as a keyed CSV in metres (Polyfit)");
  auto a = std::make_shared<FitCommandArgs>();
  cmd->add_option("WALLS", a->walls, "polyline CSV")->required();
  cmd->add_option("--out", a->out, "output CSV")->required();
  cli::add_fit_options(cmd, a->fit);
  cmd->callback([a, &out] {
    cli::guarded("fit", {a->walls}, [&] {
      const bool explicit_units = !a->fit.units.empty();
      out << run_fit_job(a->walls,
                         explicit_units ? cli::length_unit(a->fit.units, "--units")
                                        : manifest::LengthUnit::Metre,
                         explicit_units, cli::fit_options(a->fit), a->out)
          << std::endl;
    });
  });
}

}  // namespace floorcast::maptools
