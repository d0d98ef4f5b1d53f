// `map-tools grid`: a CAD print (or a ROS map) -> grid.h5 and its companions.
#include <memory>

#include "cli_util.hpp"
#include "commands.hpp"
#include "dxf_command.hpp"
#include "floorcast/manifest/building.hpp"
#include "floorcast/maptools/jobs.hpp"

namespace floorcast::maptools {
namespace {

struct GridArgs {
  std::string plan, building, from_ros, out, pixel_size, res, speck, gap_close, origin, boundary,
      close_openings, ink;
  double ink_tolerance = 0;
  std::string fill_radius;
  bool open_doors = false;
  std::string units = "m";
  std::vector<std::string> seeds;
  int module = -1;
  double threshold = 0;
  bool no_crop = false, ignore_yaw = false;
};

}  // namespace

void add_grid_command(CLI::App& app, std::ostream& out) {
  auto* cmd = app.add_subcommand(
      "grid",
      "CAD print (PNG/BMP/PGM) or ROS map -> DIR/grid.h5, grid.pgm, grid.yaml, preview.png");
  auto a = std::make_shared<GridArgs>();
  auto dxf = std::make_shared<cli::DxfArgs>();
  cli::add_dxf_options(cmd, *dxf, true);
  cmd->add_option("PLAN", a->plan, "CAD print (omit with --building or --from-ros)");
  cmd->add_option("--building", a->building, "building.yaml supplying the module's options");
  cmd->add_option("--module", a->module, "module id in building.yaml");
  cmd->add_option("--out", a->out, "output directory")->required();
  cmd->add_option("--pixel-size", a->pixel_size, "metres per pixel of the print (0.01, 1cm)");
  cmd->add_option("--res", a->res, "grid cell size (default: the pixel size)");
  cmd->add_option("--threshold", a->threshold, "ink darkness threshold in (0, 1] (default 0.35)");
  cmd->add_option("--speck", a->speck, "remove ink components smaller than this (default 3cm)");
  cmd->add_option("--gap-close", a->gap_close,
                  "close polyline breaks up to this length (default 5cm)");
  cmd->add_option("--origin", a->origin,
                  "map-frame x,y of the cropped drawing's lower-left corner (default 0,0)");
  cmd->add_option("--seed", a->seeds, "free-space seed x,y in metres (repeatable)");
  cmd->add_option("--boundary", a->boundary, "CSV ring closing the outline");
  cmd->add_option("--close-openings", a->close_openings,
                  "close outer-wall openings up to this width (default: report them as leaks)");
  cmd->add_option("--fill-radius", a->fill_radius,
                  "with a boundary, enclosed regions holding a disc of this radius (the robot's, "
                  "17cm) and covering one of twice it are free too: rooms behind closed doors "
                  "(default 0: off; tables and pillars drawn as outlines would be filled too)");
  cmd->add_flag("--open-doors", a->open_doors,
                "erase door symbols drawn in the wall colour (a quarter arc about a hinge on a "
                "wall end and its leaf), so that rooms connect through their doorways");
  cmd->add_option(
      "--ink", a->ink,
      "coloured print: only these inks are walls ('#00ff00,#ff0000'), or 'auto' for "
      "the ink `map-tools layers` guesses to be walls (default: every non-white colour)");
  cmd->add_option(
      "--ink-tolerance", a->ink_tolerance,
      "RGB distance of an anti-aliased pixel from its ink's paper-ink line (default 48)");
  cmd->add_option("--units", a->units, "units of the --boundary CSV: mm, cm, m (default m)");
  cmd->add_flag("--no-crop", a->no_crop, "keep the whole image (origin at its lower-left corner)");
  cmd->add_option("--from-ros", a->from_ros, "import a ROS map_server YAML instead of a print");
  cmd->add_flag("--ignore-yaw", a->ignore_yaw, "with --from-ros: take the image axes as map axes");
  cmd->callback([a, dxf, cmd, &out] {
    if (!dxf->dxf.empty()) {
      // The print's options mean nothing to a drawing: refused, not silently ignored (a door
      // in a DXF is its own entity: leave its layer out of --layers).
      for (const char* opt :
           {"--building", "--pixel-size", "--threshold", "--speck", "--gap-close", "--origin",
            "--close-openings", "--no-crop", "--fill-radius", "--open-doors", "--ink",
            "--ink-tolerance", "--from-ros", "--ignore-yaw"})
        if (cmd->count(opt) > 0)
          core::fail("grid --dxf: ", opt,
                     " is an option for prints; a drawing is read from its vectors (--layers, "
                     "--free-layers, --units, --res, --seed, --boundary)");
      out << cli::run_dxf_grid(*dxf, a->out, a->res, a->seeds, a->boundary,
                               cmd->count("--units") ? a->units : "", a->module)
          << std::endl;
      return;
    }
    cli::guarded("grid", {a->plan, a->from_ros, a->building}, [&] {
      GridJob job;
      job.out_dir = a->out;
      if (!a->building.empty()) {
        if (a->module < 0) core::fail("--building needs --module N");
        const manifest::Building b = manifest::load_building(a->building);
        const manifest::ModuleSpec& m = b.module(a->module);
        job.plan = m.plan;
        job.options = plan_grid_options(m);
        job.module = m.id;
        job.inputs.push_back(a->building);
        if (m.boundary) job.inputs.push_back(*m.boundary);
      } else if (a->module >= 0) {
        job.module = a->module;
      }
      if (!a->plan.empty()) job.plan = a->plan;
      if (!a->from_ros.empty()) job.from_ros = a->from_ros;
      if (job.plan.empty() && !job.from_ros)
        core::fail("grid: give PLAN, --building with --module, or --from-ros");
      job.ignore_yaw = a->ignore_yaw;
      PlanGridOptions& o = job.options;
      if (!a->pixel_size.empty())
        o.pixel_size_m = core::parse_length_m(a->pixel_size, "--pixel-size");
      else if (!a->plan.empty() && a->building.empty())
        // Read at a guessed scale, a print gives a grid of the wrong size without a word.
        core::fail("grid ", a->plan,
                   ": a print needs its scale: --pixel-size (metres per pixel, e.g. 0.01 or 1cm; "
                   "building.yaml's pixel_size_m supplies it with --building)");
      if (!a->res.empty()) {
        o.resolution_m = core::parse_length_m(a->res, "--res");
        job.ros_resolution_m = o.resolution_m;
      }
      if (cmd->count("--threshold")) o.ink_threshold = a->threshold;
      if (!a->speck.empty()) o.speck_size_m = core::parse_length_m(a->speck, "--speck");
      if (!a->gap_close.empty()) o.gap_close_m = core::parse_length_m(a->gap_close, "--gap-close");
      if (!a->origin.empty()) o.origin_m = cli::parse_length_point(a->origin, "--origin");
      if (!a->seeds.empty()) {
        o.seeds.clear();
        for (const auto& s : a->seeds) o.seeds.push_back(cli::parse_length_point(s, "--seed"));
      }
      if (!a->boundary.empty()) {
        o.boundary = read_ring_csv(a->boundary, cli::length_unit(a->units, "--units"));
        job.inputs.push_back(a->boundary);
      }
      if (!a->close_openings.empty())
        o.close_openings_m = core::parse_length_m(a->close_openings, "--close-openings");
      if (a->no_crop) o.crop = false;
      if (!a->fill_radius.empty())
        o.fill_radius_m = core::parse_length_m(a->fill_radius, "--fill-radius");
      if (a->open_doors) o.open_doors = true;
      if (!a->ink.empty()) {
        o.ink.automatic = a->ink == "auto";
        o.ink.colours.clear();
        if (!o.ink.automatic) o.ink.colours = core::parse_ink_list(a->ink, "--ink");
      }
      if (cmd->count("--ink-tolerance")) {
        if (!o.ink.active()) core::fail("--ink-tolerance needs --ink");
        o.ink.tolerance = a->ink_tolerance;
      }
      out << run_grid_job(job) << std::endl;
    });
  });
}

}  // namespace floorcast::maptools
