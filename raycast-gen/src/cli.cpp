#include "floorcast/raycast/cli.hpp"

#include <CLI/CLI.hpp>
#include <cstdio>
#include <filesystem>
#include <optional>
#include <string>

#include "floorcast/artifacts/navmesh.hpp"
#include "floorcast/artifacts/occupancy_grid.hpp"
#include "floorcast/artifacts/ray_table.hpp"
#include "floorcast/core/error.hpp"
#include "floorcast/core/file_io.hpp"
#include "floorcast/core/limits.hpp"
#include "floorcast/core/units.hpp"
#include "floorcast/core/version.hpp"
#include "floorcast/raycast/cast_table.hpp"
#include "floorcast/raycast/plot.hpp"
#include "floorcast/raycast/verify.hpp"

namespace floorcast::raycast {

namespace fs = std::filesystem;

namespace {

// verify recomputes each sample with the reference caster (about 1 us each): 1e8 is minutes.
constexpr std::size_t kMaxVerifySamples = 100'000'000;

artifacts::RangeEncoding encoding_from_cli(const std::string& s) {
  if (s == "uint16" || s == "u16") return artifacts::RangeEncoding::U16;
  if (s == "uint8" || s == "u8") return artifacts::RangeEncoding::U8;
  core::fail("--encoding '", s, "' is unknown: expected uint16 or uint8");
}

std::vector<artifacts::PolygonWithHoles> load_polygons(const fs::path& navmesh) {
  const artifacts::NavMeshFile nm = artifacts::read_navmesh_file(navmesh);
  if (nm.mesh.free_space.empty()) core::fail(navmesh.string(), ": has no free-space polygons");
  return nm.mesh.free_space;
}

// The source grid of a table: --grid, or grid.h5 beside the table (the layout of build/floors).
artifacts::OccupancyGrid grid_for(const fs::path& rays, const std::string& grid_opt) {
  const fs::path g = grid_opt.empty() ? rays.parent_path() / "grid.h5" : fs::path(grid_opt);
  if (!fs::exists(g))
    core::fail(g.string(), ": the table's source grid is missing (give it with --grid)");
  return artifacts::read_grid_file(g).grid;
}

std::vector<artifacts::PolygonWithHoles> polygons_for(const artifacts::RayTable& t,
                                                      const fs::path& rays,
                                                      const std::string& navmesh_opt) {
  if (t.meta().geometry_source != "polygons") return {};
  const fs::path n =
      navmesh_opt.empty() ? rays.parent_path() / "navmesh.h5" : fs::path(navmesh_opt);
  return load_polygons(n);
}

struct Progress {
  std::ostream& err;
  bool on;
  void operator()(const CastProgress& p) const {
    if (!on) return;
    const double f = double(p.rows_done) / p.rows_total;
    const double mrays = p.seconds > 0 ? double(p.rays_done) / p.seconds / 1e6 : 0.0;
    const double eta = f > 0 ? p.seconds * (1 - f) / f : 0.0;
    char buf[128];
    std::snprintf(buf, sizeof buf, "\r%5.1f%%  %6.1f Mrays/s  ETA %5.1f s ", 100 * f, mrays, eta);
    err << buf << std::flush;
    if (p.rows_done == p.rows_total) err << "\n";
  }
};

}  // namespace

int run_cli(int argc, const char* const* argv, std::ostream& out, std::ostream& err,
            bool err_is_terminal) {
  return run_cli(argc, argv, out, err, err_is_terminal, cast_table);
}

int run_cli(int argc, const char* const* argv, std::ostream& out, std::ostream& err,
            bool err_is_terminal, const CastTableFn& cast) {
  CLI::App app{
      "raycast-gen: the ray table (range from every free cell's centre at every angle "
      "bin) of an occupancy grid, cast with Embree against the exact geometry"};
  app.set_version_flag("--version", std::string("raycast-gen ") + core::kVersion);
  std::string grid_path, res_text, max_range_text = "12m", out_path, border = "wall",
                                   encoding = "uint16", geometry = "grid", navmesh,
                                   caster = "embree", layout = "compact";
  int angles = 360, threads = 0;
  double buffer_mib = double(CastOptions{}.buffer_budget_bytes) / double(1 << 20);
  app.add_option("--grid", grid_path, "source occupancy grid (grid.h5)");
  app.add_option("--res", res_text, "table cell size: 5cm, 50mm, 0.05 (default: the grid's)");
  app.add_option("--angles", angles, "angle bins (1..3600), bin k at k*360/N degrees")
      ->capture_default_str();
  app.add_option("--max-range", max_range_text, "range cap (default 12m)")->capture_default_str();
  app.add_option("--out", out_path, "output table (rays.h5), written atomically");
  app.add_option("--border", border, "beyond the grid: wall | max-range")->capture_default_str();
  app.add_option("--encoding", encoding, "uint16 (1 mm) | uint8 (cell size)")
      ->capture_default_str();
  app.add_option("--geometry", geometry, "cast against: grid | polygons")->capture_default_str();
  app.add_option("--navmesh", navmesh,
                 "navmesh.h5 whose free-space polygons --geometry polygons uses");
  app.add_option("--caster", caster,
                 "embree | dda (exact 2D grid traversal) | sweep (exact per-angle sweep)")
      ->capture_default_str();
  app.add_option("--threads", threads, "worker threads (0 = all cores)")->capture_default_str();
  app.add_option("--layout", layout,
                 "compact (tiles of 64 x 64 cells, zstd: the runtime decompresses on first touch) "
                 "| dense (one block the runtime maps)")
      ->capture_default_str();
  app.add_option("--buffer-mib", buffer_mib,
                 "compact: MiB of ranges held between casting and compression, whatever the "
                 "map's size (at least two tiles' worth is used)")
      ->capture_default_str();

  auto* verify =
      app.add_subcommand("verify", "recompute sampled entries with the reference caster");
  std::string v_rays, v_grid, v_navmesh;
  std::size_t samples = 100000;
  std::uint64_t seed = 1;
  verify->add_option("rays", v_rays, "table (rays.h5)")->required();
  verify->add_option("--grid", v_grid, "its source grid (default: grid.h5 beside it)");
  verify->add_option("--navmesh", v_navmesh, "its polygons (default: navmesh.h5 beside it)");
  verify->add_option("--samples", samples, "entries to recompute")->capture_default_str();
  verify->add_option("--seed", seed, "sampling seed")->capture_default_str();

  auto* plot = app.add_subcommand("plot", "draw one cell's rays to their hits over the map");
  std::string p_rays, p_grid, p_navmesh, p_cell, p_out;
  int p_size = 1000;
  plot->add_option("rays", p_rays, "table (rays.h5)")->required();
  plot->add_option("--cell", p_cell, "table cell X,Y (column, row; row 0 at the bottom)")
      ->required();
  plot->add_option("--out", p_out, "PNG to write")->required();
  plot->add_option("--grid", p_grid, "its source grid (default: grid.h5 beside it)");
  plot->add_option("--navmesh", p_navmesh, "its polygons (default: navmesh.h5 beside it)");
  plot->add_option("--size", p_size, "longer side in pixels")->capture_default_str();
  app.require_subcommand(0, 1);

  try {
    app.parse(argc, argv);
  } catch (const CLI::CallForHelp& e) {
    return app.exit(e, out, err);
  } catch (const CLI::CallForAllHelp& e) {
    return app.exit(e, out, err);
  } catch (const CLI::CallForVersion& e) {
    return app.exit(e, out, err);
  } catch (const CLI::ParseError& e) {
    err << "raycast-gen: " << e.what() << " (see --help)\n";
    return 1;
  }

  try {
    if (verify->parsed()) {
      // 0 samples would check nothing and still say PASS.
      if (samples < 1 || samples > kMaxVerifySamples)
        core::fail("verify --samples ", samples, " is out of range: expected 1 .. ",
                   kMaxVerifySamples);
      const artifacts::RayTable table = artifacts::RayTable::open(v_rays);
      const artifacts::OccupancyGrid grid = grid_for(v_rays, v_grid);
      const auto polys = polygons_for(table, v_rays, v_navmesh);
      VerifyOptions vo;
      vo.samples = samples;
      vo.seed = seed;
      const VerifyReport rep = verify_table(table, grid, polys, vo);
      out << rep.text();
      if (!rep.passed()) {
        err << "raycast-gen: verify failed: " << v_rays << " does not match its geometry\n";
        return 1;
      }
      return 0;
    }
    if (plot->parsed()) {
      const artifacts::RayTable table = artifacts::RayTable::open(p_rays);
      const artifacts::OccupancyGrid grid = grid_for(p_rays, p_grid);
      const auto polys = polygons_for(table, p_rays, p_navmesh);
      PlotOptions po;
      int x = 0, y = 0;
      char tail = 0;
      if (std::sscanf(p_cell.c_str(), "%d,%d%c", &x, &y, &tail) != 2)
        core::fail("--cell '", p_cell, "' is not X,Y (two integers: column, row)");
      po.cell = {y, x};
      po.max_side_px = p_size;
      core::refuse_output_over_input(p_out, "--out", {p_rays, p_grid, p_navmesh});
      plot_cell(table, grid, polys, po, p_out);
      out << "wrote " << p_out << "\n";
      return 0;
    }
    if (grid_path.empty()) core::fail("--grid is required (the occupancy grid to cast)");
    if (out_path.empty()) core::fail("--out is required (the ray table to write)");
    core::refuse_output_over_input(out_path, "--out", {grid_path, navmesh});
    const artifacts::GridFile gf = artifacts::read_grid_file(grid_path);
    CastOptions o;
    // Absent means the grid's cell size; a given value, 0 included, must be a cell size.
    if (!res_text.empty())
      o.resolution_m =
          core::limits::kCellSize.check(core::parse_length_m(res_text, "--res"), "--res");
    o.angle_count = angles;
    o.max_range_m = core::parse_length_m(max_range_text, "--max-range");
    o.border = casters::border_from_string(border);
    o.encoding = encoding_from_cli(encoding);
    o.geometry = geometry_source_from_string(geometry);
    o.caster = caster_kind_from_string(caster);
    if (o.caster == CasterKind::Reference)
      core::fail("--caster reference is for tests: use embree or dda");
    o.threads = threads;
    o.layout = artifacts::ray_table_layout_from_string(layout);
    if (!(buffer_mib > 0.0 && buffer_mib <= 1 << 20))
      core::fail("--buffer-mib ", buffer_mib, " is out of range: expected (0, 1048576] MiB");
    o.buffer_budget_bytes = std::size_t(buffer_mib * double(1 << 20));
    o.module = gf.provenance.module;
    if (o.geometry == GeometrySource::Polygons) {
      if (navmesh.empty()) core::fail("--geometry polygons needs --navmesh navmesh.h5");
      o.polygons = load_polygons(navmesh);
    } else if (!navmesh.empty()) {
      core::fail("--navmesh is only used with --geometry polygons");
    }
    o.progress = Progress{err, err_is_terminal};
    const CastSummary s = cast(gf.grid, o, out_path);
    out << "raycast-gen: " << out_path << ": " << s.line() << "\n";
    return 0;
  } catch (const std::exception& e) {
    err << "raycast-gen: " << e.what() << "\n";
    return 1;
  }
}

}  // namespace floorcast::raycast
