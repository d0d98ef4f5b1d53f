#include "floorcast/artifacts/info.hpp"

#include <sstream>

#include "floorcast/artifacts/navmesh.hpp"
#include "floorcast/artifacts/occupancy_grid.hpp"
#include "floorcast/artifacts/ray_table.hpp"
#include "h5.hpp"

namespace floorcast::artifacts {
namespace {

void geometry_lines(std::ostream& o, const core::GridGeometry& g) {
  o << "  grid:           " << g.rows() << " rows x " << g.cols() << " cols at " << g.resolution_m()
    << " m (" << g.width_m() << " m x " << g.height_m() << " m)\n"
    << "  origin_m:       (" << g.origin_m().x << ", " << g.origin_m().y
    << ")  lower-left corner\n";
}

std::size_t ring_points(const std::vector<PolygonWithHoles>& polys, std::size_t* holes) {
  std::size_t n = 0;
  *holes = 0;
  for (const auto& p : polys) {
    n += p.outer.size();
    *holes += p.holes.size();
    for (const auto& h : p.holes) n += h.size();
  }
  return n;
}

}  // namespace

std::string describe_artifact(const std::filesystem::path& path) {
  std::string format;
  {
    auto f = h5::File::open_read(path);
    if (!f.has_attr("format"))
      core::fail(path.string(), ": not a floorcast artifact (no 'format' attribute)");
    format = f.get_string("format");
  }
  std::ostringstream o;
  o.precision(10);
  o << path.string() << "\n  format:         " << format;
  if (format == kGridFormat) {
    const GridFile gf = read_grid_file(path);
    const auto& g = gf.grid.geometry();
    o << " v" << kGridFormatVersion << "\n";
    geometry_lines(o, g);
    const double n = double(g.cell_count());
    o << "  cells:          free " << gf.grid.count(Cell::Free) << " ("
      << 100.0 * gf.grid.count(Cell::Free) / n << " %), occupied " << gf.grid.count(Cell::Occupied)
      << ", unknown " << gf.grid.count(Cell::Unknown) << "\n"
      << "  module:         " << gf.provenance.module << "\n"
      << "  source:         " << gf.provenance.source << "\n"
      << "  source_sha256:  " << gf.provenance.source_sha256 << "\n"
      << "  grid_sha256:    " << gf.grid_sha256 << " (verified)\n"
      << "  generator:      " << gf.provenance.generator << "\n";
  } else if (format == kRaysFormat) {
    const RayTable t = RayTable::open(path);
    const auto& m = t.meta();
    std::size_t cast = 0;
    for (auto c : t.cast_mask()) cast += c != 0;
    const bool compact = m.layout == RayTableLayout::Compact;
    o << " v" << (compact ? kRaysCompactFormatVersion : kRaysFormatVersion) << "\n";
    geometry_lines(o, m.geometry);
    const double mib = 1024.0 * 1024.0;
    o << "  angles:         " << m.angles.count() << " bins, bin 0 at " << m.angles.angle0_rad()
      << " rad, step " << m.angles.step_rad() << " rad\n"
      << "  ranges:         " << to_string(m.encoding) << " x " << m.range_scale_m
      << " m per unit, max range " << m.max_range_m << " m, " << double(m.table_bytes()) / mib
      << " MiB raw\n";
    if (compact) {
      const TileCache& tc = *t.tiles();
      o << "  layout:         compact, tiles " << m.tile_cells << " x " << m.tile_cells
        << " cells (" << double(m.tile_bytes()) / mib << " MiB each), " << tc.stored_tiles()
        << " of " << tc.tile_count() << " stored, zstd\n"
        << "  stored:         " << double(tc.compressed_bytes()) / mib << " MiB compressed of "
        << double(tc.stored_tiles() * m.tile_bytes()) / mib << " MiB in stored tiles ("
        << double(tc.stored_tiles() * m.tile_bytes()) /
               double(std::max<std::uint64_t>(1, tc.compressed_bytes()))
        << " : 1)\n";
    } else {
      o << "  layout:         dense (mapped), " << double(m.table_bytes()) / mib << " MiB\n";
    }
    o << "  cast cells:     " << cast << " of " << m.geometry.cell_count() << "\n"
      << "  geometry:       " << m.geometry_source << ", border " << m.border << "\n"
      << "  module:         " << m.module << "\n"
      << "  grid_sha256:    " << m.grid_sha256 << "\n"
      << "  generator:      " << m.generator << "\n";
  } else if (format == kNavMeshFormat) {
    const NavMeshFile nf = read_navmesh_file(path);
    const auto& m = nf.mesh;
    std::size_t holes = 0, eholes = 0;
    const std::size_t pts = ring_points(m.free_space, &holes),
                      epts = ring_points(m.eroded, &eholes);
    o << " v" << kNavMeshFormatVersion << "\n"
      << "  free space:     " << m.free_space.size() << " polygons, " << holes << " holes, " << pts
      << " points\n"
      << "  eroded:         " << m.eroded.size() << " polygons, " << eholes << " holes, " << epts
      << " points (robot radius " << m.robot_radius_m << " m)\n"
      << "  triangles:      " << m.triangles.size() << " over " << m.vertices.size()
      << " vertices (validated)\n"
      << "  portals:        " << m.portals.size() << "\n";
    for (const auto& p : m.portals)
      o << "    " << p.id << ": " << to_string(p.kind) << " to module " << p.target_module << ", ("
        << p.a.x << ", " << p.a.y << ") - (" << p.b.x << ", " << p.b.y << ")\n";
    o << "  module:         " << m.module << "\n"
      << "  source:         " << nf.provenance.source << "\n"
      << "  source_sha256:  " << nf.provenance.source_sha256 << "\n"
      << "  generator:      " << nf.provenance.generator << "\n";
  } else {
    core::fail(path.string(), ": unknown floorcast format '", format, "'");
  }
  return o.str();
}

}  // namespace floorcast::artifacts
