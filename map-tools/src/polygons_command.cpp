#include <iostream>
#include <memory>

#include "cli_util.hpp"
#include "commands.hpp"
#include "floorcast/manifest/building.hpp"
#include "floorcast/maptools/jobs.hpp"

namespace floorcast {
namespace {

LengthUnit unit_of(const std::string& s) {
  const double scale = unit_scale_m(s, "--units");
  return scale == 0.001  ? LengthUnit::Millimetre
         : scale == 0.01 ? LengthUnit::Centimetre
                         : LengthUnit::Metre;
}

struct PolygonArgs {
  std::string walls, building, out, units, spacing, tolerance, radius, boundary, grid, fit_out;
  std::vector<std::string> seeds;
  int module = -1;
};

void add_fit_options(CLI::App* cmd, PolygonArgs& a) {
  cmd->add_option("--units", a.units, "CSV units: mm, cm, m (default m, or building.yaml)");
  cmd->add_option("--spacing", a.spacing, "largest node spacing on fitted arcs (default 0.1 m)");
  cmd->add_option("--tolerance", a.tolerance, "largest deviation from the curve (default 0.01 m)");
}

FitOptions fit_options(const PolygonArgs& a) {
  FitOptions f;
  if (!a.spacing.empty()) f.spacing_m = parse_length_m(a.spacing, "--spacing");
  if (!a.tolerance.empty()) f.tolerance_m = parse_length_m(a.tolerance, "--tolerance");
  f.validate();
  return f;
}

}  // namespace

void add_polygons_command(CLI::App& app) {
  auto* cmd =
      app.add_subcommand("polygons", "Polyline CSV -> DIR/navmesh.h5 and navmesh.png (CGAL)");
  auto a = std::make_shared<PolygonArgs>();
  cmd->add_option("WALLS", a->walls, "polyline CSV (omit with --building)");
  cmd->add_option("--building", a->building, "building.yaml supplying the module's options");
  cmd->add_option("--module", a->module, "module id in building.yaml");
  cmd->add_option("--out", a->out, "output directory")->required();
  add_fit_options(cmd, *a);
  cmd->add_option("--erode", a->radius,
                  "erosion radius (default: building robot_radius_m + clearance_m, else 0.2 m)");
  cmd->add_option("--boundary", a->boundary, "CSV ring: the building outline");
  cmd->add_option("--seed", a->seeds,
                  "keep only free regions holding these x,y points (repeatable)");
  cmd->add_option("--grid", a->grid, "grid.h5 to compare with (default DIR/grid.h5 when present)");
  cmd->callback([a] {
    PolygonsJob job;
    job.out_dir = a->out;
    if (!a->building.empty()) {
      if (a->module < 0) fail("--building needs --module N");
      const Building b = load_building(a->building);
      const ModuleSpec& m = b.module(a->module);
      if (!m.walls) fail(a->building, ": module ", m.id, " has no walls CSV");
      job.walls = *m.walls;
      job.units = m.csv_units;
      job.options = navmesh_options(b, m);
    } else {
      job.options.module = a->module;
    }
    if (!a->walls.empty()) job.walls = a->walls;
    if (job.walls.empty()) fail("polygons: give WALLS.csv or --building with --module");
    if (!a->units.empty()) {
      job.units = unit_of(a->units);
      job.units_explicit = true;
    }
    job.options.fit = fit_options(*a);
    if (!a->radius.empty()) job.options.erosion_m = parse_length_m(a->radius, "--erode");
    if (!a->boundary.empty()) job.options.boundary = read_ring_csv(a->boundary, job.units);
    if (!a->seeds.empty()) {
      job.options.seeds.clear();
      for (const auto& s : a->seeds) job.options.seeds.push_back(cli::parse_point(s, "--seed"));
    }
    if (!a->grid.empty()) job.grid = a->grid;
    std::cout << run_polygons_job(job) << std::endl;
  });
}

void add_fit_command(CLI::App& app) {
  auto* cmd = app.add_subcommand(
      "fit", "Polyline CSV -> fitted, repaired rings as a keyed CSV in metres (Polyfit)");
  auto a = std::make_shared<PolygonArgs>();
  cmd->add_option("WALLS", a->walls, "polyline CSV")->required();
  cmd->add_option("--out", a->fit_out, "output CSV")->required();
  add_fit_options(cmd, *a);
  cmd->callback([a] {
    const bool explicit_units = !a->units.empty();
    std::cout << run_fit_job(a->walls, explicit_units ? unit_of(a->units) : LengthUnit::Metre,
                             explicit_units, fit_options(*a), a->fit_out)
              << std::endl;
  });
}

}  // namespace floorcast
