#pragma once
// The artifact fuzzers' seed files, written by the project's own writers: a 3 x 4 grid, ray
// tables of it in both encodings, and a navmesh of a room with a pillar, tiny on purpose.
// make_artifact_seeds.cpp writes them into the committed corpora; artifact_fields_fuzz writes
// them into its scratch directory as the files whose values it patches.
#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

#include "floorcast/artifacts/navmesh.hpp"
#include "floorcast/artifacts/occupancy_grid.hpp"
#include "floorcast/artifacts/ray_table.hpp"

namespace floorcast::fuzz {

inline void write_seed_rays(const std::filesystem::path& out, const artifacts::OccupancyGrid& grid,
                            artifacts::RangeEncoding enc, int angles,
                            artifacts::RayTableLayout layout = artifacts::RayTableLayout::Dense) {
  artifacts::RayTableMeta meta;
  meta.geometry = grid.geometry();
  meta.angles = core::AngleBins(angles, 0.25);
  meta.max_range_m = 2.0;
  meta.encoding = enc;
  meta.range_scale_m =
      enc == artifacts::RangeEncoding::U16 ? 0.001 : grid.geometry().resolution_m();
  meta.grid_sha256 = grid.content_sha256();
  meta.generator = "artifact_fuzz_seeds";
  meta.module = 2;
  meta.layout = layout;
  meta.tile_cells = layout == artifacts::RayTableLayout::Compact ? artifacts::kRaysMinTileCells : 0;
  std::vector<std::uint8_t> mask(grid.cells().size());
  for (std::size_t i = 0; i < mask.size(); ++i) mask[i] = grid.cells()[i] == 0 ? 1 : 0;
  artifacts::RayTableWriter w(out, meta, mask);
  const auto g = grid.geometry();
  const std::size_t n = std::size_t(g.cols()) * std::size_t(angles);
  std::vector<std::uint16_t> all16;  // compact: the rows in one slab (whole bands of tiles)
  std::vector<std::uint8_t> all8;
  for (int r = 0; r < g.rows(); ++r) {
    std::vector<std::uint16_t> v16(n);
    std::vector<std::uint8_t> v8(n);
    for (std::size_t i = 0; i < n; ++i) {
      const std::size_t cell = std::size_t(r) * std::size_t(g.cols()) + i / std::size_t(angles);
      v16[i] = mask[cell] ? std::uint16_t(50 + 10 * (i % 7)) : 0;
      v8[i] = mask[cell] ? std::uint8_t(1 + i % 5) : 0;
    }
    if (layout == artifacts::RayTableLayout::Compact) {
      all16.insert(all16.end(), v16.begin(), v16.end());
      all8.insert(all8.end(), v8.begin(), v8.end());
    } else if (enc == artifacts::RangeEncoding::U16) {
      w.write_rows(r, 1, v16.data());
    } else {
      w.write_rows(r, 1, v8.data());
    }
  }
  if (layout == artifacts::RayTableLayout::Compact)
    w.write_rows(0, g.rows(),
                 enc == artifacts::RangeEncoding::U16 ? static_cast<const void*>(all16.data())
                                                      : static_cast<const void*>(all8.data()));
  w.commit();
}

// Writes DIR/grid/{small,one_cell}.h5, DIR/rays/{u16,u8,compact}.h5, DIR/navmesh/room.h5.
inline void write_seed_artifacts(const std::filesystem::path& dir) {
  for (const char* sub : {"grid", "rays", "navmesh"})
    std::filesystem::create_directories(dir / sub);
  // Row 0 at the bottom: a wall row, a free row with one unknown cell, a wall row.
  const core::GridGeometry g(3, 4, 0.05, {1.0, -2.0});
  const artifacts::OccupancyGrid grid(g, {1, 1, 1, 1, 1, 0, 0, 2, 1, 1, 1, 1});
  artifacts::write_grid_file(dir / "grid" / "small.h5", grid,
                             {"plan.png", std::string(64, 'a'), "artifact_fuzz_seeds", 2});
  artifacts::write_grid_file(dir / "grid" / "one_cell.h5",
                             artifacts::OccupancyGrid(core::GridGeometry(1, 1, 1.0)), {});

  write_seed_rays(dir / "rays" / "u16.h5", grid, artifacts::RangeEncoding::U16, 8);
  write_seed_rays(dir / "rays" / "u8.h5", grid, artifacts::RangeEncoding::U8, 3);
  write_seed_rays(dir / "rays" / "compact.h5", grid, artifacts::RangeEncoding::U16, 8,
                  artifacts::RayTableLayout::Compact);

  // A 4 x 3 m room with a 1 m pillar, eroded by 0.2 m; the mesh is the eroded room's outer
  // square in two triangles (the mesh reader checks indices and adjacency, not the hole).
  artifacts::NavMesh m;
  m.module = 2;
  m.robot_radius_m = 0.2;
  m.free_space = {{{{0, 0}, {4, 0}, {4, 3}, {0, 3}}, {{{1.5, 1}, {1.5, 2}, {2.5, 2}, {2.5, 1}}}}};
  m.eroded = {{{{0.2, 0.2}, {3.8, 0.2}, {3.8, 2.8}, {0.2, 2.8}}, {}}};
  m.vertices = {{0.2, 0.2}, {3.8, 0.2}, {3.8, 2.8}, {0.2, 2.8}};
  m.triangles = {{{0, 1, 2}}, {{0, 2, 3}}};
  m.adjacency = {{{-1, -1, 1}}, {{0, -1, -1}}};
  m.portals = {{"d02-03", artifacts::PortalKind::Door, 3, {4, 1}, {4, 2}},
               {"l02", artifacts::PortalKind::Lift, 7, {0.5, 0.5}, {1, 0.5}}};
  artifacts::write_navmesh_file(dir / "navmesh" / "room.h5", m,
                                {"walls.csv", std::string(64, 'b'), "artifact_fuzz_seeds"});
  // navmesh/empty.h5 (a mesh without triangles) was written by the writer before it refused
  // such meshes (issue 16); it stays in the corpus as an input the reader must refuse.
}

}  // namespace floorcast::fuzz
