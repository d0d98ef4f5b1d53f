#include "floorcast/maptools/jobs.hpp"

#include <chrono>
#include <cstdio>
#include <sstream>

#include "floorcast/artifacts/navmesh.hpp"
#include "floorcast/artifacts/occupancy_grid.hpp"
#include "floorcast/core/atomic_file.hpp"
#include "floorcast/core/error.hpp"
#include "floorcast/core/file_io.hpp"
#include "floorcast/core/limits.hpp"
#include "floorcast/core/sha256.hpp"
#include "floorcast/core/version.hpp"
#include "floorcast/logs/log.hpp"
#include "floorcast/logs/render.hpp"
#include "floorcast/maptools/bounds.hpp"
#include "floorcast/maptools/polyline_csv.hpp"
#include "floorcast/rosmap/ros_map.hpp"
#include "output_set.hpp"

namespace floorcast::maptools {
namespace {

using Clock = std::chrono::steady_clock;

double seconds_since(Clock::time_point t0) {
  return std::chrono::duration<double>(Clock::now() - t0).count();
}

void make_out_dir(const std::filesystem::path& dir) {
  std::error_code ec;
  std::filesystem::create_directories(dir, ec);
  if (ec) core::fail(dir.string(), ": cannot create the output directory: ", ec.message());
}

std::string fmt(int decimals, double v) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.*f", decimals, v);
  return buf;
}

// --out naming an input (`grid --from-ros DIR/grid.yaml --out DIR`) would destroy the input
// while it is read: refused before anything is written (same device and inode, so links and
// other spellings are caught).
void refuse_outputs_over_inputs(const std::vector<std::filesystem::path>& outputs,
                                const std::vector<std::filesystem::path>& inputs) {
  for (const auto& o : outputs)
    for (const auto& i : inputs)
      if (!i.empty()) core::refuse_output_over_input(o, "--out", {i});
}

const std::vector<std::string> kGridOutputs = {"grid.h5", "grid.pgm", "grid.yaml", "preview.png"};

std::vector<std::filesystem::path> under(const std::filesystem::path& dir,
                                         const std::vector<std::string>& names) {
  std::vector<std::filesystem::path> out;
  for (const auto& n : names) out.push_back(dir / n);
  return out;
}

}  // namespace

artifacts::Ring read_ring_csv(const std::filesystem::path& path, manifest::LengthUnit unit) {
  const PolylineCsv csv = read_polyline_csv(path, to_string(unit));
  if (csv.polylines.size() != 1)
    core::fail(path.string(), ": a boundary file holds one ring, found ", csv.polylines.size(),
               " polylines");
  FitOptions fit;
  return fit_ring(csv.polylines.front(), fit, path.string()).ring;
}

PlanGridOptions plan_grid_options(const manifest::ModuleSpec& m) {
  PlanGridOptions o;
  o.pixel_size_m = m.pixel_size_m;
  o.resolution_m = m.resolution_m;
  o.gap_close_m = m.gap_close_m;
  o.origin_m = m.origin_m.value_or(core::Vec2{});
  o.seeds = m.seeds;
  if (m.boundary) o.boundary = read_ring_csv(*m.boundary, m.csv_units);
  o.ink.colours = m.ink;
  o.ink.automatic = m.ink_auto;
  o.ink.tolerance = m.ink_tolerance;
  return o;
}

NavMeshOptions navmesh_options(const manifest::Building& b, const manifest::ModuleSpec& m) {
  NavMeshOptions o;
  o.erosion_m = b.robot_radius_m + b.clearance_m;
  if (m.boundary) o.boundary = read_ring_csv(*m.boundary, m.csv_units);
  o.seeds = m.seeds;
  o.module = m.id;
  o.portals = b.portals_of(m.id);
  return o;
}

void write_grid_outputs(const std::filesystem::path& dir, const artifacts::OccupancyGrid& grid,
                        const artifacts::GridProvenance& provenance,
                        const std::vector<core::Vec2>& seeds,
                        const std::vector<ClosedOpening>& closed) {
  make_out_dir(dir);
  OutputSet set;
  set.add(dir / "grid.h5", [&](const std::filesystem::path& tmp) {
    artifacts::write_grid_file(tmp, grid, provenance);
  });
  const rosmap::RosMapFiles ros = rosmap::encode_ros_map(grid, dir / "grid.pgm");
  set.add_bytes(dir / "grid.pgm", ros.image);
  set.add_bytes(dir / "grid.yaml", ros.yaml);
  set.add_bytes(dir / "preview.png", render_grid_preview(grid, seeds, std::nullopt, closed));
  set.commit();
}

namespace {
std::string run_grid_job_in(const GridJob& job);
}  // namespace

std::string run_grid_job(const GridJob& job) {
  // A failed run leaves no directory it created (an empty --out looks like a result); one
  // holding the leak's preview.png stays.
  std::error_code ec;
  const bool existed = std::filesystem::exists(job.out_dir, ec);
  try {
    return run_grid_job_in(job);
  } catch (...) {
    if (!existed && std::filesystem::is_directory(job.out_dir, ec) &&
        std::filesystem::is_empty(job.out_dir, ec))
      std::filesystem::remove(job.out_dir, ec);
    throw;
  }
}

namespace {

std::string run_grid_job_in(const GridJob& job) {
  const auto t0 = Clock::now();
  {
    std::vector<std::filesystem::path> inputs = job.inputs;
    inputs.push_back(job.plan);
    if (job.from_ros) {
      inputs.push_back(*job.from_ros);
      inputs.push_back(rosmap::read_ros_map_yaml(*job.from_ros).image);
    }
    refuse_outputs_over_inputs(under(job.out_dir, kGridOutputs), inputs);
  }
  make_out_dir(job.out_dir);
  artifacts::OccupancyGrid grid(core::GridGeometry(1, 1, 1.0));
  artifacts::GridProvenance prov;
  prov.module = job.module;
  std::vector<core::Vec2> seeds;
  std::vector<ClosedOpening> closed;
  std::string input, regions;
  if (job.from_ros) {
    rosmap::RosMap ros = rosmap::load_ros_map(*job.from_ros);
    grid = rosmap::to_occupancy_grid(ros, job.ignore_yaw);
    if (job.ros_resolution_m > 0 && job.ros_resolution_m != grid.geometry().resolution_m())
      grid = resample_grid(grid, job.ros_resolution_m);
    prov.source = job.from_ros->string();
    prov.source_sha256 = core::sha256_file(ros.meta.image);
    prov.generator = core::str_cat("map-tools ", core::kVersion, " grid --from-ros",
                                   job.ignore_yaw ? " --ignore-yaw" : "",
                                   " resolution_m=", grid.geometry().resolution_m());
    input =
        core::str_cat(job.from_ros->filename().string(), " ", ros.width, "x", ros.height, " px");
  } else {
    const PlanGridResult r = build_plan_grid(job.plan, job.options);
    if (r.no_region) {
      core::write_file_atomically(job.out_dir / "preview.png",
                                  render_grid_preview(r.grid, {}, std::nullopt, {}, r.candidates));
      std::string list;
      for (std::size_t i = 0; i < r.candidates.size() && i < 5; ++i)
        list += core::str_cat(i ? "; " : "", "(", fmt(2, r.candidates[i].centre_m.x), ", ",
                              fmt(2, r.candidates[i].centre_m.y), ") m ",
                              fmt(2, r.candidates[i].area_m2), " m^2");
      core::fail(job.plan.string(),
                 ": no enclosed region: every clear pixel is connected to the drawing's edge; "
                 "give seed points (--seed x,y) and close the outline (--boundary); the clear "
                 "regions, largest first: ",
                 list.empty() ? "none" : list, "; see ", (job.out_dir / "preview.png").string());
    }
    if (r.leak) {
      core::write_file_atomically(job.out_dir / "preview.png",
                                  render_grid_preview(r.grid, r.seeds_m, r.leak));
      core::fail(
          job.plan.string(), ": free space leaks to the outside through an opening about ",
          fmt(2, r.leak->width_m), " m wide at (", fmt(2, r.leak->location_m.x), ", ",
          fmt(2, r.leak->location_m.y), ") m, reaching the drawing's edge at (",
          fmt(2, r.leak->edge_m.x), ", ", fmt(2, r.leak->edge_m.y),
          ") m; close the opening in the plan, give a boundary ring (--boundary or the module's "
          "boundary in building.yaml), pass --close-openings WIDTH, or raise --gap-close; see ",
          (job.out_dir / "preview.png").string());
    }
    grid = r.grid;
    seeds = r.seeds_m;
    if (r.doors_opened > 0) regions += core::str_cat(", ", r.doors_opened, " doors opened");
    if (r.regions_added > 0)
      regions += core::str_cat(", ", r.regions_added, " enclosed regions filled");
    if (!r.disconnected.empty()) {
      regions += core::str_cat(", ", r.disconnected.size(),
                               " free regions not connected to the largest:");
      for (std::size_t i = 0; i < r.disconnected.size() && i < 10; ++i)
        regions += core::str_cat(i ? ";" : "", " (", fmt(2, r.disconnected[i].centre_m.x), ", ",
                                 fmt(2, r.disconnected[i].centre_m.y), ") m ",
                                 fmt(2, r.disconnected[i].area_m2), " m^2");
      if (r.disconnected.size() > 10) regions += core::str_cat("; ...");
    }
    closed = r.closed_openings;
    prov.source = job.plan.string();
    prov.source_sha256 = core::sha256_file(job.plan);
    prov.generator = core::str_cat("map-tools ", core::kVersion, " grid ", job.options.describe());
    std::string inks;
    for (const InkColour& k : r.inks_used) inks += core::str_cat(inks.empty() ? "" : ",", k.hex());
    if (!inks.empty())
      inks = core::str_cat(", ink ", job.options.ink.automatic ? "auto: walls " : "", inks);
    input = core::str_cat(job.plan.filename().string(), " ", r.image_width, "x", r.image_height,
                          " px (crop ", r.crop_width, "x", r.crop_height, " at ", r.crop_x, ",",
                          r.crop_y, ", ", r.specks_removed, " specks removed", inks, ")");
  }
  if (grid.count(artifacts::Cell::Free) == 0)
    core::fail(prov.source, ": the grid has no free cell (", grid.geometry().cols(), " x ",
               grid.geometry().rows(), " cells at ", grid.geometry().resolution_m(),
               " m, each overlapping a wall or the unknown): a coarser cell than the rooms "
               "(--res, resolution_m) or a print without free space");
  write_grid_outputs(job.out_dir, grid, prov, seeds, closed);
  const core::GridGeometry& g = grid.geometry();
  const double free = 100.0 * double(grid.count(artifacts::Cell::Free)) / double(g.cell_count());
  std::string closures;
  for (const ClosedOpening& o : closed)
    closures += core::str_cat(closures.empty() ? ", closed outer openings at" : ",", " (",
                              fmt(2, o.centre_m.x), ", ", fmt(2, o.centre_m.y), ") ~",
                              fmt(2, o.width_m), " m");
  // Plausibility (issue 15): a print read at the wrong scale gives a sliver of free space, or
  // a "building" the size of a desk.
  std::string warnings;
  const double free_m2 = double(grid.count(artifacts::Cell::Free)) * g.resolution_m() *
                         g.resolution_m();
  if (free < 5.0)
    warnings += core::str_cat("\nmap-tools grid: warning: free space is only ", fmt(1, free),
                              " % of the drawing: check --pixel-size (", g.resolution_m(),
                              " m cells), the seeds and --ink");
  if (free_m2 < 2.0)
    warnings += core::str_cat("\nmap-tools grid: warning: the free space is ", fmt(2, free_m2),
                              " m^2, the size of a desk: check --pixel-size");
  return core::str_cat("map-tools grid: ", input, " -> ", g.cols(), "x", g.rows(), " cells @ ",
                       g.resolution_m(), " m, free ", fmt(1, free), " %", closures, regions,
                       ", ", fmt(2, seconds_since(t0)), " s -> ", job.out_dir.string(), warnings);
}

}  // namespace

std::string run_polygons_job(const PolygonsJob& job) {
  const auto t0 = Clock::now();
  {
    std::vector<std::filesystem::path> inputs = job.inputs;
    inputs.push_back(job.walls);
    if (job.grid) inputs.push_back(*job.grid);
    refuse_outputs_over_inputs(under(job.out_dir, {"navmesh.h5", "navmesh.png"}), inputs);
  }
  make_out_dir(job.out_dir);
  const PolylineCsv csv = read_polyline_csv(job.walls, to_string(job.units), job.units_explicit);
  const NavMeshBuild b = build_navmesh(csv.polylines, job.options, job.walls.string());
  artifacts::NavMeshProvenance prov;
  prov.source = job.walls.string();
  prov.source_sha256 = core::sha256_file(job.walls);
  prov.generator = core::str_cat("map-tools ", core::kVersion, " polygons units=", csv.unit,
                                 " spacing_m=", job.options.fit.spacing_m,
                                 " tolerance_m=", job.options.fit.tolerance_m,
                                 " erosion_m=", job.options.erosion_m, " outline=", b.outline);
  std::optional<artifacts::OccupancyGrid> grid;
  const std::filesystem::path grid_path = job.grid.value_or(job.out_dir / "grid.h5");
  if (job.grid || std::filesystem::exists(grid_path))
    grid = artifacts::read_grid_file(grid_path).grid;
  OutputSet set;
  set.add(job.out_dir / "navmesh.h5", [&](const std::filesystem::path& tmp) {
    artifacts::write_navmesh_file(tmp, b.mesh, prov);
  });
  set.add_bytes(job.out_dir / "navmesh.png",
                render_navmesh_preview(b.mesh, grid ? &*grid : nullptr));
  set.commit();
  std::string agreement;
  if (grid) {
    const Agreement a = compare_free_space(*grid, b.mesh.free_space);
    agreement = core::str_cat(", agrees with ", grid_path.filename().string(), ": IoU ",
                              fmt(3, a.iou), ", largest offset ", fmt(2, a.largest_offset_m), " m");
  }
  std::size_t holes = 0;
  for (const auto& p : b.mesh.free_space) holes += p.holes.size();
  return core::str_cat("map-tools polygons: ", job.walls.filename().string(), " ", b.ring_count,
                       " rings (outline: ", b.outline, ") -> ", b.mesh.free_space.size(),
                       " free polygons with ", holes, " holes, ", b.mesh.eroded.size(),
                       " eroded by ", job.options.erosion_m, " m, ", b.mesh.triangles.size(),
                       " triangles, ", b.mesh.portals.size(), " portals", agreement, ", ",
                       fmt(2, seconds_since(t0)), " s -> ", job.out_dir.string());
}

std::string run_from_log_job(const FromLogJob& job) {
  core::limits::kCellSize.check(job.resolution_m, "from-log --res");
  core::limits::kMaxRange.check(job.max_range_m, "from-log --max-range");
  bounds::kMargin.check(job.margin_m, "from-log --margin");
  if (!(job.occupied_ratio > 0 && job.occupied_ratio <= 1))
    core::fail("from-log --occupied-ratio ", job.occupied_ratio, " must lie in (0, 1]");
  refuse_outputs_over_inputs(under(job.out_dir, kGridOutputs), {job.log});
  logs::RenderOptions o;
  o.resolution_m = job.resolution_m;
  o.max_range_m = job.max_range_m;
  o.margin_m = job.margin_m;
  o.occupied_ratio = job.occupied_ratio;
  o.mount = job.mount;
  const logs::Log log = logs::read_log_file(job.log, o.max_range_m);
  const logs::RenderedGrid r = logs::render_scans(log, o);
  const artifacts::OccupancyGrid grid(r.geometry, r.cells);
  if (grid.count(artifacts::Cell::Free) == 0)
    core::fail(job.log.string(), ": no cell was seen free (", r.scans_used, " scans, ",
               r.beams_used, " beams used at --max-range ", job.max_range_m,
               " m): the grid would be all unknown or occupied; check --max-range and the log's "
               "range units");
  artifacts::GridProvenance prov;
  prov.source = job.log.string();
  prov.source_sha256 = core::sha256_file(job.log);
  prov.generator = std::string("map-tools from-log ") + core::kVersion;
  prov.module = job.module;
  write_grid_outputs(job.out_dir, grid, prov);
  std::ostringstream line;  // default stream precision: the line reads as it always has
  line << "from-log: " << r.scans_used << " scans, " << r.beams_used << " beams -> "
       << grid.geometry().rows() << " x " << grid.geometry().cols() << " cells at "
       << grid.geometry().resolution_m() << " m (" << grid.count(artifacts::Cell::Free) << " free, "
       << grid.count(artifacts::Cell::Occupied) << " occupied) -> "
       << (job.out_dir / "grid.h5").string();
  return line.str();
}

std::string run_fit_job(const std::filesystem::path& walls, manifest::LengthUnit units,
                        bool units_explicit, const FitOptions& fit,
                        const std::filesystem::path& out) {
  fit.validate();
  refuse_outputs_over_inputs({out}, {walls});
  const PolylineCsv csv = read_polyline_csv(walls, to_string(units), units_explicit);
  std::vector<Polyline> fitted;
  std::size_t before = 0, after = 0;
  for (const Polyline& pl : csv.polylines) {
    const NamedRing r = fit_ring(pl, fit, walls.string());
    before += pl.points.size();
    after += r.ring.size();
    fitted.push_back({r.id, r.ring, {}, {}});
  }
  core::write_file_atomically(out, format_polyline_csv(fitted));
  return core::str_cat("map-tools fit: ", walls.filename().string(), " ", csv.polylines.size(),
                       " polylines, ", before, " -> ", after, " nodes -> ", out.string());
}

}  // namespace floorcast::maptools
