// The DXF branches of `map-tools grid`, `polygons` and `layers` (dxf_command.hpp).
#include "dxf_command.hpp"

#include <memory>

#include "cli_util.hpp"
#include "floorcast/core/parse.hpp"
#include "floorcast/maptools/dxf_maps.hpp"
#include "floorcast/maptools/jobs.hpp"

namespace floorcast::maptools::cli {
namespace {

std::vector<std::string> split_layers(const std::vector<std::string>& given) {
  // --layers A,B and --layers A --layers B both give [A, B].
  std::vector<std::string> out;
  for (const std::string& g : given) {
    std::size_t from = 0;
    while (from <= g.size()) {
      const std::size_t comma = std::min(g.find(',', from), g.size());
      if (comma > from) out.push_back(g.substr(from, comma - from));
      from = comma + 1;
    }
  }
  return out;
}

DxfMapOptions map_options(const DxfArgs& a, const std::string& units, const std::string& boundary,
                          const std::vector<std::string>& seeds, int module, const FitOptions& fit,
                          std::vector<std::filesystem::path>& inputs) {
  DxfMapOptions o;
  o.layers = split_layers(a.layers);
  o.free_layers = split_layers(a.free_layers);
  if (!units.empty()) o.read.unit_m = dxf_unit_m(units, "--units");
  o.navmesh.fit = fit;
  // Curves are flattened finer than the rings are fitted, so the fit decides the outline.
  o.read.tolerance_m = std::min(0.005, fit.tolerance_m / 2);
  o.navmesh.module = module;
  if (!boundary.empty()) {
    // The boundary CSV is in the drawing's units when --units names a CSV unit, else metres.
    const std::string u = units == "mm" || units == "cm" ? units : "m";
    o.navmesh.boundary = read_ring_csv(boundary, length_unit(u, "--units"));
    inputs.push_back(boundary);
  }
  for (const auto& s : seeds) o.navmesh.seeds.push_back(parse_length_point(s, "--seed"));
  return o;
}

}  // namespace

void add_dxf_options(CLI::App* cmd, DxfArgs& a, bool grid) {
  cmd->add_option("--dxf", a.dxf, "DXF drawing (ASCII) instead of a print or CSV");
  cmd->add_option("--layers", a.layers,
                  "with --dxf: layers of the walls and obstacles, closed outlines (A,B or "
                  "repeated)");
  cmd->add_option("--free-layers", a.free_layers,
                  "with --dxf: layers of rooms/zones; free space = their union minus the walls");
  if (grid)
    cmd->add_option("--tolerance", a.tolerance,
                    "with --dxf: largest deviation of the outlines from the curves (default "
                    "0.01 m, as polygons --tolerance)");
}

std::string run_dxf_grid(const DxfArgs& a, const std::string& out, const std::string& res,
                         const std::vector<std::string>& seeds, const std::string& boundary,
                         const std::string& units, int module) {
  std::string name = "grid";
  std::string result;
  guarded(name, {a.dxf}, [&] {
    DxfGridJob job;
    job.dxf = a.dxf;
    job.out_dir = out;
    FitOptions fit;
    if (!a.tolerance.empty()) fit.tolerance_m = core::parse_length_m(a.tolerance, "--tolerance");
    fit.validate();
    job.options = map_options(a, units, boundary, seeds, module, fit, job.inputs);
    if (!res.empty()) job.resolution_m = core::parse_length_m(res, "--res");
    result = run_dxf_grid_job(job);
  });
  return result;
}

std::string run_dxf_polygons(const DxfArgs& a, const std::string& out, const FitArgs& fit,
                             const std::string& erode, const std::string& boundary,
                             const std::vector<std::string>& seeds, const std::string& grid,
                             int module) {
  std::string result;
  guarded("polygons", {a.dxf}, [&] {
    DxfPolygonsJob job;
    job.dxf = a.dxf;
    job.out_dir = out;
    job.options = map_options(a, fit.units, boundary, seeds, module, fit_options(fit), job.inputs);
    if (!erode.empty()) job.options.navmesh.erosion_m = core::parse_length_m(erode, "--erode");
    if (!grid.empty()) job.grid = grid;
    result = run_dxf_polygons_job(job);
  });
  return result;
}

}  // namespace floorcast::maptools::cli
