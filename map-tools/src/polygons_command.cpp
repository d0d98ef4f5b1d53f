// `map-tools polygons`: a polyline CSV -> navmesh.h5 and navmesh.png.
#include <memory>

#include "cli_util.hpp"
#include "commands.hpp"
#include "dxf_command.hpp"
#include "fit_options.hpp"
#include "floorcast/manifest/building.hpp"
#include "floorcast/maptools/jobs.hpp"

namespace floorcast::maptools {
namespace {

struct PolygonArgs {
  std::string walls, building, out, radius, boundary, grid;
  cli::FitArgs fit;
  std::vector<std::string> seeds;
  int module = -1;
};

}  // namespace

void add_polygons_command(CLI::App& app, std::ostream& out) {
  auto* cmd =
      app.add_subcommand("polygons", "Polyline CSV -> DIR/navmesh.h5 and navmesh.png (CGAL)");
  auto a = std::make_shared<PolygonArgs>();
  auto dxf = std::make_shared<cli::DxfArgs>();
  cli::add_dxf_options(cmd, *dxf, false);
  cmd->add_option("WALLS", a->walls, "polyline CSV (omit with --building)");
  cmd->add_option("--building", a->building, "building.yaml supplying the module's options");
  cmd->add_option("--module", a->module, "module id in building.yaml");
  cmd->add_option("--out", a->out, "output directory")->required();
  cli::add_fit_options(cmd, a->fit);
  cmd->add_option("--erode", a->radius,
                  "erosion radius (default: building robot_radius_m + clearance_m, else 0.2 m)");
  cmd->add_option("--boundary", a->boundary, "CSV ring: the building outline");
  cmd->add_option("--seed", a->seeds,
                  "keep only free regions holding these x,y points (repeatable)");
  cmd->add_option("--grid", a->grid, "grid.h5 to compare with (default DIR/grid.h5 when present)");
  cmd->callback([a, dxf, &out] {
    if (!dxf->dxf.empty()) {
      out << cli::run_dxf_polygons(*dxf, a->out, a->fit, a->radius, a->boundary, a->seeds,
                                   a->grid, a->module)
          << std::endl;
      return;
    }
    cli::guarded("polygons", {a->walls, a->building}, [&] {
      PolygonsJob job;
      job.out_dir = a->out;
      if (!a->building.empty()) {
        if (a->module < 0) core::fail("--building needs --module N");
        const manifest::Building b = manifest::load_building(a->building);
        const manifest::ModuleSpec& m = b.module(a->module);
        if (!m.walls) core::fail(a->building, ": module ", m.id, " has no walls CSV");
        job.walls = *m.walls;
        job.units = m.csv_units;
        job.options = navmesh_options(b, m);
        job.inputs.push_back(a->building);
        if (m.boundary) job.inputs.push_back(*m.boundary);
      } else {
        job.options.module = a->module;
      }
      if (!a->walls.empty()) job.walls = a->walls;
      if (job.walls.empty()) core::fail("polygons: give WALLS.csv or --building with --module");
      if (!a->fit.units.empty()) {
        job.units = cli::length_unit(a->fit.units, "--units");
        job.units_explicit = true;
      }
      job.options.fit = cli::fit_options(a->fit);
      if (!a->radius.empty()) job.options.erosion_m = core::parse_length_m(a->radius, "--erode");
      if (!a->boundary.empty()) {
        job.options.boundary = read_ring_csv(a->boundary, job.units);
        job.inputs.push_back(a->boundary);
      }
      if (!a->seeds.empty()) {
        job.options.seeds.clear();
        for (const auto& s : a->seeds)
          job.options.seeds.push_back(cli::parse_length_point(s, "--seed"));
      }
      if (!a->grid.empty()) job.grid = a->grid;
      out << run_polygons_job(job) << std::endl;
    });
  });
}

}  // namespace floorcast::maptools
