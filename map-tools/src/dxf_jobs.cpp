// `map-tools grid --dxf` and `map-tools polygons --dxf`: one drawing, one free space, two maps.
#include <chrono>
#include <cstdio>
#include <set>

#include "floorcast/artifacts/navmesh.hpp"
#include "floorcast/core/error.hpp"
#include "floorcast/core/file_io.hpp"
#include "floorcast/core/limits.hpp"
#include "floorcast/core/sha256.hpp"
#include "floorcast/core/version.hpp"
#include "floorcast/maptools/bounds.hpp"
#include "floorcast/maptools/dxf_maps.hpp"
#include "floorcast/maptools/jobs.hpp"
#include "output_set.hpp"

namespace floorcast::maptools {
namespace {

using Clock = std::chrono::steady_clock;

double seconds_since(Clock::time_point t0) {
  return std::chrono::duration<double>(Clock::now() - t0).count();
}

std::string fmt(int decimals, double v) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.*f", decimals, v);
  return buf;
}

std::string joined(const std::vector<std::string>& v) {
  std::string s;
  for (const auto& x : v) s += core::str_cat(s.empty() ? "" : ",", x);
  return s;
}

void refuse_over_inputs(const std::filesystem::path& dir, const std::vector<std::string>& names,
                        std::vector<std::filesystem::path> inputs) {
  for (const auto& n : names)
    for (const auto& i : inputs)
      if (!i.empty()) core::refuse_output_over_input(dir / n, "--out", {i});
}

// What both maps were made from, for their provenance: the same text makes the same free space.
std::string describe(const DxfMapOptions& o, const DxfDrawing& d) {
  std::string s = core::str_cat("layers=", joined(o.layers));
  if (!o.free_layers.empty()) s += core::str_cat(" free_layers=", joined(o.free_layers));
  s += core::str_cat(" unit_m=", d.unit_m, " tolerance_m=", o.read.tolerance_m,
                     " join_m=", o.join_m, " fit_tolerance_m=", o.navmesh.fit.tolerance_m);
  if (o.navmesh.boundary) s += core::str_cat(" boundary=", o.navmesh.boundary->size(), "pts");
  for (const core::Vec2& v : o.navmesh.seeds) s += core::str_cat(" seed=(", v.x, ",", v.y, ")");
  return s;
}

}  // namespace

DxfMaps build_dxf_maps(const std::filesystem::path& dxf, const DxfMapOptions& o) {
  if (o.layers.empty() && o.free_layers.empty())
    core::fail(dxf.string(),
               ": name the layers the walls are drawn on (--layers WALLS[,...]; "
               "`map-tools layers ",
               dxf.string(), "` lists them)");
  bounds::kGapClose.check(o.join_m, "join distance of DXF pieces");
  DxfReadOptions read = o.read;
  read.layers = o.layers;
  for (const auto& l : o.free_layers)
    if (std::find(read.layers.begin(), read.layers.end(), l) == read.layers.end())
      read.layers.push_back(l);
    else
      core::fail(dxf.string(), ": layer ", l, " is given both as walls (--layers) and as free ",
                 "space (--free-layers)");
  DxfMaps out;
  out.drawing = read_dxf(dxf, read);
  const std::vector<Polyline> walls = dxf_outlines(out.drawing, o.layers, o.join_m);
  NavMeshOptions nav = o.navmesh;
  if (!o.free_layers.empty()) nav.regions = dxf_outlines(out.drawing, o.free_layers, o.join_m);
  out.outlines = walls.size();
  out.build = build_navmesh(walls, nav, dxf.string());
  return out;
}

std::string run_dxf_grid_job(const DxfGridJob& job) {
  const auto t0 = Clock::now();
  std::vector<std::filesystem::path> inputs = job.inputs;
  inputs.push_back(job.dxf);
  refuse_over_inputs(job.out_dir, {"grid.h5", "grid.pgm", "grid.yaml", "preview.png"}, inputs);
  core::limits::kCellSize.check(job.resolution_m, "grid resolution (--res)");
  DxfMapOptions o = job.options;
  o.navmesh.erosion_m = 0;  // the grid is the drawn free space; erosion is the navmesh's
  const DxfMaps m = build_dxf_maps(job.dxf, o);
  const auto& free = m.build.mesh.free_space;
  std::vector<std::string> drawn = o.layers;
  drawn.insert(drawn.end(), o.free_layers.begin(), o.free_layers.end());
  const core::GridGeometry g = dxf_grid_geometry(m.drawing, drawn, job.resolution_m);
  const artifacts::OccupancyGrid grid = rasterize_free_space(free, g);
  if (grid.count(artifacts::Cell::Free) == 0)
    core::fail(job.dxf.string(), ": no cell of ", job.resolution_m,
               " m lies wholly in the free space: the rooms are narrower than a cell; use a "
               "finer --res or check the units (",
               m.drawing.units, ")");
  artifacts::GridProvenance prov;
  prov.source = job.dxf.string();
  prov.source_sha256 = core::sha256_file(job.dxf);
  prov.generator =
      core::str_cat("map-tools ", core::kVersion, " grid --dxf ", describe(job.options, m.drawing),
                    " resolution_m=", job.resolution_m);
  prov.module = job.options.navmesh.module;
  write_grid_outputs(job.out_dir, grid, prov, job.options.navmesh.seeds);
  const double pct = 100.0 * double(grid.count(artifacts::Cell::Free)) / double(g.cell_count());
  return core::str_cat("map-tools grid: ", job.dxf.filename().string(), " (", m.drawing.units, ", ",
                       m.drawing.paths.size(), " curves, ", m.outlines,
                       " outlines, free space: ", m.build.outline, ") -> ", g.cols(), "x", g.rows(),
                       " cells @ ", g.resolution_m(), " m, free ", fmt(1, pct), " %, ",
                       fmt(2, seconds_since(t0)), " s -> ", job.out_dir.string());
}

std::string run_dxf_polygons_job(const DxfPolygonsJob& job) {
  const auto t0 = Clock::now();
  std::vector<std::filesystem::path> inputs = job.inputs;
  inputs.push_back(job.dxf);
  if (job.grid) inputs.push_back(*job.grid);
  refuse_over_inputs(job.out_dir, {"navmesh.h5", "navmesh.png"}, inputs);
  const DxfMaps m = build_dxf_maps(job.dxf, job.options);
  const artifacts::NavMesh& mesh = m.build.mesh;
  std::optional<artifacts::OccupancyGrid> grid;
  const std::filesystem::path grid_path = job.grid.value_or(job.out_dir / "grid.h5");
  if (job.grid || std::filesystem::exists(grid_path))
    grid = artifacts::read_grid_file(grid_path).grid;
  artifacts::NavMeshProvenance prov;
  prov.source = job.dxf.string();
  prov.source_sha256 = core::sha256_file(job.dxf);
  prov.generator =
      core::str_cat("map-tools ", core::kVersion, " polygons --dxf ",
                    describe(job.options, m.drawing), " erosion_m=", job.options.navmesh.erosion_m);
  std::error_code ec;
  std::filesystem::create_directories(job.out_dir, ec);
  if (ec) core::fail(job.out_dir.string(), ": cannot create the output directory: ", ec.message());
  OutputSet set;
  set.add(job.out_dir / "navmesh.h5", [&](const std::filesystem::path& tmp) {
    artifacts::write_navmesh_file(tmp, mesh, prov);
  });
  set.add_bytes(job.out_dir / "navmesh.png", render_navmesh_preview(mesh, grid ? &*grid : nullptr));
  set.commit();
  std::string agreement;
  if (grid) {
    const Agreement a = compare_free_space(*grid, mesh.free_space);
    agreement = core::str_cat(", agrees with ", grid_path.filename().string(), ": IoU ",
                              fmt(3, a.iou), ", largest offset ", fmt(2, a.largest_offset_m), " m");
  }
  std::size_t holes = 0;
  for (const auto& p : mesh.free_space) holes += p.holes.size();
  return core::str_cat("map-tools polygons: ", job.dxf.filename().string(), " (", m.drawing.units,
                       ") ", m.outlines, " outlines (free space: ", m.build.outline, ") -> ",
                       mesh.free_space.size(), " free polygons with ", holes, " holes, ",
                       mesh.eroded.size(), " eroded by ", job.options.navmesh.erosion_m, " m, ",
                       mesh.triangles.size(), " triangles", agreement, ", ",
                       fmt(2, seconds_since(t0)), " s -> ", job.out_dir.string());
}

}  // namespace floorcast::maptools
