// `map-tools layers`: which colour of a print is which CAD layer (issue 15).
#include <memory>

#include "cli_util.hpp"
#include "commands.hpp"
#include "floorcast/core/units.hpp"
#include "floorcast/maptools/dxf.hpp"
#include "floorcast/maptools/jobs.hpp"

namespace floorcast::maptools {
namespace {

struct LayersArgs {
  std::string plan, out, pixel_size, units;
  double tolerance = 48;
};

}  // namespace

void add_layers_command(CLI::App& app, std::ostream& out) {
  auto* cmd = app.add_subcommand(
      "layers",
      "The ink colours of a coloured print, or the layers of a DXF drawing, each with a guess of "
      "what it holds (walls, doors, furniture, text, dimensions); with --out, DIR/layers.png: "
      "one panel each");
  auto a = std::make_shared<LayersArgs>();
  cmd->add_option("PLAN", a->plan, "coloured CAD print (PNG/BMP/PGM) or DXF drawing (.dxf)")
      ->required();
  cmd->add_option("--out", a->out, "directory for layers.png (the contact sheet)");
  cmd->add_option("--pixel-size", a->pixel_size,
                  "metres per pixel, for the guess's lengths (default 1cm)");
  cmd->add_option(
      "--ink-tolerance", a->tolerance,
      "RGB distance of an anti-aliased pixel from its ink's paper-ink line (default 48)");
  cmd->add_option("--units", a->units,
                  "a .dxf drawing's units (mm, cm, dm, m, in, ft), overriding $INSUNITS");
  cmd->callback([a, &out] {
    cli::guarded("layers", {a->plan}, [&] {
      LayersJob job;
      job.plan = a->plan;
      if (!a->out.empty()) job.out_dir = a->out;
      if (!a->pixel_size.empty())
        job.pixel_size_m = core::parse_length_m(a->pixel_size, "--pixel-size");
      job.tolerance = a->tolerance;
      if (!a->units.empty()) job.unit_m = dxf_unit_m(a->units, "--units");
      out << run_layers_job(job) << std::flush;
    });
  });
}

}  // namespace floorcast::maptools
