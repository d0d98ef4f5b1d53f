#include "floorcast/raycast/cast_table.hpp"

#include <tbb/blocked_range.h>
#include <tbb/global_control.h>
#include <tbb/parallel_for.h>

#include <algorithm>
#include <atomic>
#include <cmath>
#include <cstring>
#include <functional>
#include <future>
#include <limits>
#include <numbers>
#include <numeric>

#include "floorcast/casters/casters.hpp"
#include "floorcast/casters/sweep.hpp"
#include "floorcast/core/error.hpp"
#include "floorcast/core/limits.hpp"
#include "floorcast/core/version.hpp"

namespace floorcast::raycast {

const char* to_string(GeometrySource g) { return g == GeometrySource::Grid ? "grid" : "polygons"; }
GeometrySource geometry_source_from_string(const std::string& s) {
  if (s == "grid") return GeometrySource::Grid;
  if (s == "polygons") return GeometrySource::Polygons;
  core::fail("unknown geometry '", s, "': expected grid or polygons");
}

const char* to_string(CasterKind k) {
  switch (k) {
    case CasterKind::Embree:
      return "embree";
    case CasterKind::Dda:
      return "dda";
    case CasterKind::Sweep:
      return "sweep";
    case CasterKind::Reference:
      return "reference";
  }
  return "?";
}
CasterKind caster_kind_from_string(const std::string& s) {
  if (s == "embree") return CasterKind::Embree;
  if (s == "dda") return CasterKind::Dda;
  if (s == "sweep") return CasterKind::Sweep;
  if (s == "reference") return CasterKind::Reference;
  core::fail("unknown caster '", s, "': expected embree, dda, sweep or reference");
}

std::string CastSummary::line() const {
  const double mrays = seconds > 0 ? double(rays) / seconds / 1e6 : 0.0;
  char buf[256];
  std::snprintf(buf, sizeof buf, "cells cast %zu/%zu, rays %llu, %.2f s, %.1f Mrays/s, %.1f MiB",
                cells_cast, cells, static_cast<unsigned long long>(rays), seconds, mrays,
                double(bytes) / (1024.0 * 1024.0));
  std::string text = buf;
  if (layout == artifacts::RayTableLayout::Compact) {
    std::snprintf(buf, sizeof buf, " compact (%.1f MiB raw, %.1f : 1)",
                  double(raw_bytes) / (1024.0 * 1024.0),
                  bytes > 0 ? double(raw_bytes) / double(bytes) : 0.0);
    text += buf;
  }
  return text;
}

void validate(const CastOptions& o, const artifacts::OccupancyGrid& grid) {
  if (o.angle_count < 1 || o.angle_count > core::AngleBins::kMaxCount)
    core::fail("--angles ", o.angle_count, " is out of range: expected 1..",
               core::AngleBins::kMaxCount);
  core::limits::kMaxRange.check(o.max_range_m, "--max-range");
  // 0 = the grid's cell size (CastOptions); anything else is a cell size of its own.
  if (o.resolution_m != 0.0) core::limits::kCellSize.check(o.resolution_m, "--res");
  const double res = o.resolution_m == 0.0 ? grid.geometry().resolution_m() : o.resolution_m;
  const casters::TableLattice lat = casters::table_lattice(grid.geometry(), res);
  // A max range below one stored unit would store every range as 0 (an all-zero table).
  const double unit_m =
      o.encoding == artifacts::RangeEncoding::U16 ? 0.001 : lat.geometry.resolution_m();
  if (o.max_range_m < 2 * unit_m)
    core::fail("--max-range ", o.max_range_m, " m is less than two stored units of ", unit_m,
               " m (", to_string(o.encoding), "): every range would read 0 or 1 unit");
  if (o.encoding == artifacts::RangeEncoding::U16 && o.max_range_m / 0.001 > 65535.0)
    core::fail("--max-range ", o.max_range_m, " m exceeds uint16's reach of 65.535 m at 1 mm");
  if (o.encoding == artifacts::RangeEncoding::U8 &&
      o.max_range_m / lat.geometry.resolution_m() > 255.0 + 1e-9)
    core::fail("--max-range ", o.max_range_m, " m exceeds uint8's reach of 255 cells of ",
               lat.geometry.resolution_m(), " m = ", 255 * lat.geometry.resolution_m(),
               " m: use --encoding uint16 or a smaller --max-range");
  if (o.geometry == GeometrySource::Polygons && o.polygons.empty())
    core::fail("--geometry polygons needs free-space polygons (--navmesh): none given");
  if (o.geometry == GeometrySource::Polygons &&
      (o.caster == CasterKind::Dda || o.caster == CasterKind::Sweep))
    core::fail("--caster ", to_string(o.caster),
               " works on grids only: use --caster embree with --geometry polygons");
  if (o.threads < 0) core::fail("--threads ", o.threads, " is negative");
  if (o.tile_rows != 1 && o.tile_rows != 2 && o.tile_rows != 4 && o.tile_rows != 8 &&
      o.tile_rows != 16)
    core::fail("packet tile height ", o.tile_rows, " is not 1, 2, 4, 8 or 16");
  if (o.packets && o.caster != CasterKind::Embree)
    core::fail("a packet strategy groups Embree rays: it needs --caster embree, not ",
               to_string(o.caster));
  if (o.packets && (o.packets->cells_per_call() < 1 || o.packets->cells_per_call() > 4096))
    core::fail("packet strategy: ", o.packets->cells_per_call(),
               " cells per call, expected 1 .. 4096");
}

artifacts::RayTableMeta table_meta(const artifacts::OccupancyGrid& grid, const CastOptions& o) {
  validate(o, grid);
  const double res = o.resolution_m == 0.0 ? grid.geometry().resolution_m() : o.resolution_m;
  artifacts::RayTableMeta m;
  m.geometry = casters::table_lattice(grid.geometry(), res).geometry;
  m.angles = core::AngleBins(o.angle_count);
  m.max_range_m = o.max_range_m;
  m.encoding = o.encoding;
  m.range_scale_m = o.encoding == artifacts::RangeEncoding::U16 ? 0.001 : m.geometry.resolution_m();
  m.grid_sha256 = grid.content_sha256();
  m.geometry_source = to_string(o.geometry);
  m.border = to_string(o.border);
  m.generator = std::string("raycast-gen ") + core::kVersion;
  m.module = o.module;
  m.layout = o.layout;
  m.tile_cells = o.layout == artifacts::RayTableLayout::Compact ? o.tile_cells : 0;
  try {
    m.validate();
  } catch (const core::Error& e) {
    core::fail("--layout ", to_string(o.layout), ": ", e.what());
  }
  return m;
}

// ---------------------------------------------------------------------------------------------
struct TableCaster::Impl {
  const artifacts::OccupancyGrid& grid;
  CastOptions opt;
  casters::TableLattice lattice;
  std::vector<core::Vec2> dirs;
  std::unique_ptr<EmbreeScene> scene;
  std::unique_ptr<casters::GridDdaCaster> dda;
  std::unique_ptr<casters::SegmentCaster> segments;
  std::unique_ptr<casters::ReferenceGridCaster> reference;
  std::unique_ptr<tbb::global_control> threads;
  std::atomic<std::uint64_t> rays{0}, settled{0};
  double scale;
  // The sweep casts the whole table at once (it works angle by angle): kept here, rows are
  // copied out of it.
  std::unique_ptr<std::uint8_t[]> whole;  // uninitialised: sweep_table writes every byte

  Impl(const artifacts::OccupancyGrid& g, const CastOptions& o, const artifacts::RayTableMeta& meta)
      : grid(g),
        opt(o),
        lattice(casters::table_lattice(g.geometry(), meta.geometry.resolution_m())),
        scale(meta.range_scale_m) {
    opt.progress = nullptr;
    for (int k = 0; k < o.angle_count; ++k) {
      const double th = meta.angles.angle(k);
      dirs.push_back({std::cos(th), std::sin(th)});
    }
    if (o.threads > 0)
      threads = std::make_unique<tbb::global_control>(tbb::global_control::max_allowed_parallelism,
                                                      std::size_t(o.threads));
    std::vector<casters::Segment> segs;
    if (o.geometry == GeometrySource::Grid) {
      segs = o.merge_segments ? casters::grid_boundary_segments(g, o.border)
                              : casters::grid_boundary_unit_edges(g, o.border);
      dda = std::make_unique<casters::GridDdaCaster>(g, o.border, o.max_range_m);
      if (o.caster == CasterKind::Reference)
        reference = std::make_unique<casters::ReferenceGridCaster>(g, o.border, o.max_range_m);
    } else {
      segs = casters::polygon_segments(o.polygons,
                                       o.border == casters::Border::Wall ? &g.geometry() : nullptr);
      segments = std::make_unique<casters::SegmentCaster>(segs, o.max_range_m);
    }
    if (o.caster == CasterKind::Embree)
      scene = std::make_unique<EmbreeScene>(std::move(segs), g.geometry(), o.embree);
    if (scene && opt.packets) opt.packets->prepare(g, o, lattice, *scene);
  }

  // The exact answer for one ray, from whichever exact caster fits the geometry.
  double exact(core::Vec2 origin, core::Vec2 dir) const {
    if (reference) return reference->range_m(origin, std::atan2(dir.y, dir.x));
    return dda ? dda->cast(origin, dir) : segments->cast(origin, dir);
  }

  template <class T>
  T encode(double r) const {
    constexpr double kMax = double(std::numeric_limits<T>::max());
    // r >= 0: adding 0.5 and truncating rounds to nearest without a libm call per entry.
    return T(std::min(r / scale + 0.5, kMax));
  }

  // Casts table rows [row0, row0 + h) into out (h rows, theta innermost). The band's castable
  // cells are listed tile by tile (tile_rows x 16 / tile_rows cells), so 16 consecutive list
  // entries are neighbours: one coherent packet.
  template <class T>
  void cast_band(int row0, int h, const std::vector<std::uint8_t>& mask, T* out) {
    const core::GridGeometry& tg = lattice.geometry;
    const int cols = tg.cols(), A = opt.angle_count;
    const int th = opt.tile_rows, tw = 16 / opt.tile_rows;
    const bool all_cells = scene && opt.packets && opt.packets->cast_blocked_cells();
    std::fill(out, out + std::size_t(h) * std::size_t(cols) * std::size_t(A), T(0));
    std::vector<core::CellIndex> cells;
    for (int c0 = 0; c0 < cols; c0 += tw)
      for (int r = row0; r < row0 + std::min(h, th); ++r)
        for (int c = c0; c < std::min(cols, c0 + tw); ++c)
          if (mask[tg.linear({r, c})] || all_cells) cells.push_back({r, c});
    for (int r0 = row0 + th; r0 < row0 + h; r0 += th)  // h > th only for tile_rows == 1
      for (int c0 = 0; c0 < cols; c0 += tw)
        for (int r = r0; r < std::min(row0 + h, r0 + th); ++r)
          for (int c = c0; c < std::min(cols, c0 + tw); ++c)
            if (mask[tg.linear({r, c})] || all_cells) cells.push_back({r, c});
    auto store = [&](core::CellIndex c, int k, double r) {
      if (mask[tg.linear(c)])
        out[(std::size_t(c.row - row0) * std::size_t(cols) + std::size_t(c.col)) * A + k] =
            encode<T>(r);
    };
    std::uint64_t n_settled = 0;
    auto settle = [&](core::Vec2 o, core::Vec2 d, double r) {
      if (r != kUnsettled) return r;
      ++n_settled;
      return exact(o, d);
    };
    const int n = int(cells.size());
    if (!scene) {
      for (core::CellIndex c : cells) {
        const core::Vec2 o = tg.cell_center(c);
        for (int k = 0; k < A; ++k) store(c, k, exact(o, dirs[k]));
      }
    } else if (!opt.packets) {
      core::Vec2 origins[16];
      std::vector<double> r(std::size_t(A) * 16);
      for (int i0 = 0; i0 < n; i0 += 16) {
        const int m = std::min(16, n - i0);
        for (int i = 0; i < m; ++i) origins[i] = tg.cell_center(cells[i0 + i]);
        scene->cast_tile16(origins, m, dirs.data(), A, opt.max_range_m, r.data());
        for (int i = 0; i < m; ++i)
          for (int k = 0; k < A; ++k)
            store(cells[i0 + i], k, settle(origins[i], dirs[k], r[std::size_t(k) * 16 + i]));
      }
    } else {
      const int g = opt.packets->cells_per_call();
      std::vector<core::Vec2> origins(static_cast<std::size_t>(g));
      std::vector<double> r(std::size_t(A) * std::size_t(g));
      for (int i0 = 0; i0 < n; i0 += g) {
        const int m = std::min(g, n - i0);
        for (int i = 0; i < m; ++i) origins[std::size_t(i)] = tg.cell_center(cells[i0 + i]);
        opt.packets->cast(*scene, std::span(cells).subspan(std::size_t(i0), std::size_t(m)),
                          std::span(origins).first(std::size_t(m)), dirs, opt.max_range_m,
                          r.data());
        for (int i = 0; i < m; ++i)
          for (int k = 0; k < A; ++k)
            store(cells[i0 + i], k,
                  settle(origins[std::size_t(i)], dirs[k],
                         r[std::size_t(i) * std::size_t(A) + std::size_t(k)]));
      }
    }
    rays += std::uint64_t(n) * std::uint64_t(A);
    settled += n_settled;
  }
};

TableCaster::TableCaster(const artifacts::OccupancyGrid& grid, const CastOptions& options)
    : meta_(table_meta(grid, options)) {
  const core::GridGeometry& src = grid.geometry();
  const casters::TableLattice lat = casters::table_lattice(src, meta_.geometry.resolution_m());
  mask_.assign(meta_.geometry.cell_count(), 0);
  std::size_t cast = 0;
  for (int r = 0; r < meta_.geometry.rows(); ++r)
    for (int c = 0; c < meta_.geometry.cols(); ++c) {
      const core::CellIndex t{r, c};
      bool free = false;
      if (options.geometry == GeometrySource::Grid) {
        const core::CellIndex s = lat.source_cell(t);
        free = src.contains(s) && grid.at(s) == artifacts::Cell::Free;
      } else {
        const core::Vec2 p = meta_.geometry.cell_center(t);
        free = src.cell_containing(p).has_value() && casters::inside_any(options.polygons, p);
      }
      mask_[meta_.geometry.linear(t)] = free ? 1 : 0;
      cast += free;
    }
  if (cast == 0)
    core::fail(options.geometry == GeometrySource::Grid
                   ? "the grid has no free cell at the table's cell centres: nothing to cast"
                   : "no table cell centre lies inside the free-space polygons: nothing to cast");
  impl_ = std::make_unique<Impl>(grid, options, meta_);
}

TableCaster::~TableCaster() = default;

std::size_t TableCaster::segment_count() const {
  return impl_->scene ? impl_->scene->segment_count()
                      : (impl_->segments ? impl_->segments->segments().size() : 0);
}
std::uint64_t TableCaster::rays_cast() const { return impl_->rays; }
std::uint64_t TableCaster::rays_settled_exactly() const { return impl_->settled; }

namespace {
// The sweep's blocks of angles on TBB's threads (the sweep itself is threading-free).
void tbb_for(int n, const std::function<void(int)>& body) { tbb::parallel_for(0, n, body); }
}  // namespace

void TableCaster::cast_rows(int row0, int n, void* out) {
  if (row0 < 0 || n < 0 || row0 + n > meta_.geometry.rows())
    core::fail("rows [", row0, ", ", row0 + n, ") outside the table's ", meta_.geometry.rows(),
               " rows");
  const std::size_t row_values = std::size_t(meta_.geometry.cols()) * meta_.angles.count();
  if (impl_->opt.caster == CasterKind::Sweep) {
    Impl& m = *impl_;
    if (!m.whole) {
      m.whole.reset(new std::uint8_t[meta_.table_bytes()]);
      if (meta_.encoding == artifacts::RangeEncoding::U16)
        casters::sweep_table(m.grid, m.lattice, m.opt.border, m.dirs, m.opt.max_range_m, mask_,
                             m.scale, reinterpret_cast<std::uint16_t*>(m.whole.get()), tbb_for);
      else
        casters::sweep_table(m.grid, m.lattice, m.opt.border, m.dirs, m.opt.max_range_m, mask_,
                             m.scale, m.whole.get(), tbb_for);
      std::size_t cast = 0;
      for (std::uint8_t c : mask_) cast += c;
      m.rays += std::uint64_t(cast) * std::uint64_t(meta_.angles.count());
    }
    const std::size_t row_bytes = row_values * meta_.bytes_per_range();
    std::memcpy(out, m.whole.get() + std::size_t(row0) * row_bytes, std::size_t(n) * row_bytes);
    return;
  }
  const int th = impl_->opt.tile_rows;
  const int bands = (n + th - 1) / th;
  // One task per band of tile_rows rows: packets are formed within a band from the band alone,
  // so the output cannot depend on how TBB splits the range.
  tbb::parallel_for(
      tbb::blocked_range<int>(0, bands, 1), [&](const tbb::blocked_range<int>& range) {
        for (int b = range.begin(); b < range.end(); ++b) {
          const int r = b * th, h = std::min(th, n - r);
          if (meta_.encoding == artifacts::RangeEncoding::U16)
            impl_->cast_band(row0 + r, h, mask_,
                             static_cast<std::uint16_t*>(out) + std::size_t(r) * row_values);
          else
            impl_->cast_band(row0 + r, h, mask_,
                             static_cast<std::uint8_t*>(out) + std::size_t(r) * row_values);
        }
      });
}

// ---------------------------------------------------------------------------------------------
CastSummary cast_table(const artifacts::OccupancyGrid& grid, const CastOptions& options,
                       const std::filesystem::path& out) {
  using Clock = std::chrono::steady_clock;
  const auto t0 = Clock::now();
  TableCaster caster(grid, options);
  const artifacts::RayTableMeta& meta = caster.meta();
  artifacts::RayTableWriter writer(out, meta, caster.cast_mask());
  const int rows = meta.geometry.rows();
  const std::size_t row_bytes =
      std::size_t(meta.geometry.cols()) * meta.angles.count() * meta.bytes_per_range();
  // Slabs of about 8 MiB: big contiguous writes, little memory (two slabs in flight: one being
  // cast while the previous one is written). A multiple of the tile height, so that no packet
  // tile is cut by a slab boundary; compact: of the table's tiles too (a band of tiles is
  // compressed from one slab), so at least one band: 2 x tile_cells rows in memory.
  const std::size_t th =
      meta.layout == artifacts::RayTableLayout::Compact
          ? std::lcm(std::size_t(options.tile_rows), std::size_t(meta.tile_cells))
          : std::size_t(options.tile_rows);
  const int slab = int(
      std::clamp<std::size_t>((std::size_t{8} << 20) / row_bytes / th * th, th, std::size_t(rows)));
  std::vector<std::uint8_t> buf[2];
  buf[0].resize(row_bytes * std::size_t(slab));
  buf[1].resize(row_bytes * std::size_t(slab));
  std::future<void> pending;
  int which = 0;
  for (int row0 = 0; row0 < rows; row0 += slab) {
    const int n = std::min(slab, rows - row0);
    caster.cast_rows(row0, n, buf[which].data());
    if (pending.valid()) pending.get();
    pending = std::async(std::launch::async, [&writer, row0, n, data = buf[which].data()] {
      writer.write_rows(row0, n, data);
    });
    which ^= 1;
    if (options.progress)
      options.progress({row0 + n, rows, caster.rays_cast(),
                        std::chrono::duration<double>(Clock::now() - t0).count()});
  }
  if (pending.valid()) pending.get();
  const std::uint64_t stored = writer.stored_bytes();
  writer.commit();
  CastSummary s;
  s.layout = meta.layout;
  s.raw_bytes = meta.table_bytes();
  s.cells = meta.geometry.cell_count();
  s.cells_cast = std::size_t(std::count(caster.cast_mask().begin(), caster.cast_mask().end(), 1));
  s.rays = caster.rays_cast();
  s.rays_settled_exactly = caster.rays_settled_exactly();
  s.segments = caster.segment_count();
  s.bytes = stored;
  s.seconds = std::chrono::duration<double>(Clock::now() - t0).count();
  return s;
}

artifacts::RayTable build_table(const artifacts::OccupancyGrid& grid, const CastOptions& options,
                                const std::filesystem::path& out) {
  cast_table(grid, options, out);
  return artifacts::RayTable::open(out, {grid.content_sha256(), std::nullopt, options.angle_count});
}

std::unique_ptr<core::RangeSource> reference_caster(const artifacts::OccupancyGrid& grid,
                                                    const CastOptions& o) {
  if (o.geometry == GeometrySource::Grid)
    return std::make_unique<casters::ReferenceGridCaster>(grid, o.border, o.max_range_m);
  auto polygons = o.polygons;
  return std::make_unique<casters::SegmentCaster>(
      casters::polygon_segments(o.polygons,
                                o.border == casters::Border::Wall ? &grid.geometry() : nullptr),
      o.max_range_m, [polygons](core::Vec2 p) { return casters::inside_any(polygons, p); });
}

}  // namespace floorcast::raycast
