#pragma once
// manifest::Building a ray table (docs/raycast.md): for every table cell whose centre lies in free
// space and every angle bin k (heading k * 2 pi / angle_count), the exact range from the cell's
// centre to the obstacle geometry, capped at the max range, streamed row by row into rays.h5 with
// floorcast::artifacts::RayTableWriter. Cells not cast read 0.
//
// Usage from a test (e.g. the MCL's), with a small grid:
//   raycast::CastOptions opt;             // 360 bins, 12 m, border wall, uint16 mm, Embree
//   opt.angle_count = 72;
//   artifacts::RayTable table = raycast::build_table(grid, opt, dir / "rays.h5");
#include <chrono>
#include <cstdint>
#include <filesystem>
#include <functional>
#include <memory>
#include <span>
#include <string>
#include <vector>

#include "floorcast/artifacts/navmesh.hpp"
#include "floorcast/artifacts/occupancy_grid.hpp"
#include "floorcast/artifacts/ray_table.hpp"
#include "floorcast/casters/scene.hpp"
#include "floorcast/core/range_source.hpp"
#include "floorcast/raycast/embree_scene.hpp"

namespace floorcast::raycast {

enum class GeometrySource { Grid, Polygons };
const char* to_string(GeometrySource g);  // "grid" | "polygons"
GeometrySource geometry_source_from_string(const std::string& s);

// Which caster fills the table. Embree (the default) is the fast path; Dda (GridDdaCaster, exact
// grid traversal) and Sweep (sweep_table, a per-angle sweep) are the pure-2D alternatives for
// grids; Reference is the slow oracle (tests).
enum class CasterKind { Embree, Dda, Sweep, Reference };
const char* to_string(CasterKind k);  // "embree" | "dda" | "sweep" | "reference"
CasterKind caster_kind_from_string(const std::string& s);

struct CastOptions;

// The seam for how a band's Embree rays are grouped into calls. The table builder casts tiles
// of 16 neighbouring cells, every angle in one packet set-up (EmbreeScene::cast_tile16); the
// benchmark plugs its alternatives in here (docs/performance.md#raycast-gen: 16 angles from one
// cell, rtcIntersect1M streams, single rays, rays started at their clearance, casting the
// blocked cells too), and the product does not carry them.
class PacketStrategy {
 public:
  virtual ~PacketStrategy() = default;
  // Once per TableCaster, before any cast(), single-threaded: per-table state (e.g. clearances).
  virtual void prepare(const artifacts::OccupancyGrid& /*grid*/, const CastOptions& /*options*/,
                       const casters::TableLattice& /*lattice*/, const EmbreeScene& /*scene*/) {}
  // How many cells cast() takes at most per call.
  virtual int cells_per_call() const { return 16; }
  // Also cast the cells that are not free (their rays are thrown away; they still read 0).
  virtual bool cast_blocked_cells() const { return false; }
  // The rays from the centres `origins[i]` of `cells[i]` (table lattice) in every direction
  // dirs[k]: out[i * dirs.size() + k] = the range capped at max_range_m, or kUnsettled (the
  // caller settles those exactly). Called from several threads at once.
  virtual void cast(const EmbreeScene& scene, std::span<const core::CellIndex> cells,
                    std::span<const core::Vec2> origins, std::span<const core::Vec2> dirs,
                    double max_range_m, double* out) const = 0;
};

struct CastProgress {
  int rows_done = 0, rows_total = 0;
  std::uint64_t rays_done = 0;
  double seconds = 0;
};

struct CastOptions {
  double resolution_m = 0.0;  // table cell size; 0 = the grid's (see table_lattice)
  int angle_count = 360;      // 1..3600
  double max_range_m = 12.0;  // > 0, finite
  casters::Border border = casters::Border::Wall;
  artifacts::RangeEncoding encoding =
      artifacts::RangeEncoding::U16;  // uint16 mm, or uint8 in table cells
  GeometrySource geometry = GeometrySource::Grid;
  std::vector<artifacts::PolygonWithHoles>
      polygons;  // the free space, for GeometrySource::Polygons
  CasterKind caster = CasterKind::Embree;
  // Packet tile: tile_rows x (16 / tile_rows) neighbouring cells (1, 2, 4, 8 or 16 rows). 4 x 4
  // is the most compact, hence the most coherent (performance.md). The cells of a band are
  // listed tile by tile whichever strategy casts them.
  int tile_rows = 4;
  // Embree only: another grouping of the rays (the benchmark's); empty = the tiles above.
  std::shared_ptr<PacketStrategy> packets;
  EmbreeTuning embree;
  bool merge_segments = true;  // merge unit boundary edges into maximal runs (benchmark: false)
  int threads = 0;             // 0 = all cores
  int module = -1;             // recorded in the table
  // dense (mapped by the runtime) or compact (tiles of kRaysTileCells, zstd; raycast-gen's
  // default, docs/formats.md#raysh5).
  artifacts::RayTableLayout layout = artifacts::RayTableLayout::Dense;
  int tile_cells = artifacts::kRaysTileCells;  // compact only
  // Compact only: the ranges held in memory between casting and compression (two column
  // blocks of one band of tiles, one being cast while the other is compressed and written),
  // whatever the map's width and height. A block is at least one tile wide (2 x 2.8 MiB at 64
  // cells and 360 bins of uint16), so a budget below two tiles holds two tiles.
  std::size_t buffer_budget_bytes = std::size_t{64} << 20;
  std::function<void(const CastProgress&)> progress;  // called after each slab of rows
};

struct CastSummary {
  std::size_t cells = 0, cells_cast = 0;
  std::uint64_t rays = 0;
  std::uint64_t rays_settled_exactly = 0;  // by a fallback exact caster (Embree grazing a corner)
  std::size_t segments = 0;
  double seconds = 0;
  std::uint64_t bytes = 0;      // the table's range data as stored (compressed when compact)
  std::uint64_t raw_bytes = 0;  // the same, uncompressed (rows x cols x angles x encoding)
  artifacts::RayTableLayout layout = artifacts::RayTableLayout::Dense;
  // The ranges held in memory at once while casting (the slab or column-block buffers): bounded
  // by CastOptions::buffer_budget_bytes when compact.
  std::uint64_t buffer_bytes = 0;
  // "cells cast 512345/1000000, rays 184444200, 3.21 s, 57.5 Mrays/s, 686.6 MiB"
  std::string line() const;
};

// Checks options against the grid (resolution, angle count, max range, the encoding's reach,
// polygons present) and throws floorcast::core::Error naming the option.
void validate(const CastOptions& options, const artifacts::OccupancyGrid& grid);

// The metadata a table cast from `grid` with `options` carries.
artifacts::RayTableMeta table_meta(const artifacts::OccupancyGrid& grid,
                                   const CastOptions& options);

// The casting engine without the file: the lattice, the mask of cells to cast, the geometry and
// the caster. cast_rows fills table rows [row0, row0 + n) in parallel (TBB), row-major, theta
// innermost, values of the options' encoding. The result does not depend on the thread count:
// the rays of a band of tile_rows rows are grouped into packets by the band alone, and every entry
// is settled by the same exact arithmetic whichever packet it sits in.
class TableCaster {
 public:
  TableCaster(const artifacts::OccupancyGrid& grid, const CastOptions& options);
  ~TableCaster();
  const artifacts::RayTableMeta& meta() const { return meta_; }
  const std::vector<std::uint8_t>& cast_mask() const { return mask_; }
  std::size_t segment_count() const;
  void cast_rows(int row0, int n, void* out);
  // Table rows [row0, row0 + n), columns [col0, col0 + ncols) into out (n rows of ncols cells,
  // theta innermost): the same values cast_rows gives those cells (the same packets are cast).
  // col0 a multiple of 16 / tile_rows. Blocks along the same rows are cheapest left to right.
  void cast_block(int row0, int n, int col0, int ncols, void* out);
  std::uint64_t rays_cast() const;
  std::uint64_t rays_settled_exactly() const;

 private:
  struct Impl;
  // prefix_[b] = the cells listed for casting in columns [0, col0) of the b-th band of tile_rows
  // rows from row0 (where a block's first packet starts).
  void count_listed_to(int row0, int n, int col0);
  artifacts::RayTableMeta meta_;
  std::vector<std::uint8_t> mask_;
  int prefix_row0_ = -1, prefix_rows_ = 0, prefix_col_ = 0;
  std::vector<std::size_t> prefix_;
  std::unique_ptr<Impl> impl_;
};

// Compact: how many tile columns one block of a band holds, so that two blocks fit
// options.buffer_budget_bytes (at least one tile; the whole width when tiles are smaller than
// the packet tiles). cast_table and raycast-gen-mpi cast and encode a band block by block.
int column_block_tiles(const artifacts::RayTableMeta& meta, const CastOptions& options);

// Casts the whole table and writes it atomically to `out` (no partial file on any error).
CastSummary cast_table(const artifacts::OccupancyGrid& grid, const CastOptions& options,
                       const std::filesystem::path& out);
// cast_table, then artifacts::RayTable::open of the result.
artifacts::RayTable build_table(const artifacts::OccupancyGrid& grid, const CastOptions& options,
                                const std::filesystem::path& out);

// The exact core::RangeSource for a grid or polygon geometry as `options` describe it (the oracle
// for verify and for other components' tests): ReferenceGridCaster or SegmentCaster.
std::unique_ptr<core::RangeSource> reference_caster(const artifacts::OccupancyGrid& grid,
                                                    const CastOptions& options);

}  // namespace floorcast::raycast
