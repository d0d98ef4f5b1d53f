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

  // Whether the band lists cell c (the cells whose rays are cast).
  bool listed(const std::vector<std::uint8_t>& mask, core::CellIndex c) const {
    return mask[lattice.geometry.linear(c)] ||
           (scene && opt.packets && opt.packets->cast_blocked_cells());
  }

  // The cells of the band of rows [row0, row0 + h) (h <= tile_rows) in the order packets are cut
  // from: column groups of tw = 16 / tile_rows columns left to right, rows then columns within a
  // group. Packets are runs of `g` consecutive entries of this list over the whole width. A
  // column block [c0, c1) (c0 a multiple of tw) casts the packets that hold one of its cells,
  // the same packets a cast of the whole width makes (so the same rays in the same calls), and
  // keeps the entries inside the block: the packet that straddles a block's edge is cast by
  // both blocks. `before` = the number of listed cells left of c0 (count_listed_to).
  void list_block(const std::vector<std::uint8_t>& mask, int row0, int h, int c0, int c1,
                  std::size_t before, int g, std::vector<core::CellIndex>& cells) const {
    const core::GridGeometry& tg = lattice.geometry;
    const int cols = tg.cols(), tw = 16 / opt.tile_rows;
    cells.clear();
    // The start of the packet holding the block's first cell: `skip` listed cells left of c0,
    // walked back group by group.
    std::size_t skip = before % std::size_t(g);
    std::vector<core::CellIndex> back;
    for (int gc = c0 - tw; gc >= 0 && back.size() < skip; gc -= tw)
      for (int r = row0 + h - 1; r >= row0 && back.size() < skip; --r)
        for (int c = std::min(cols, gc + tw) - 1; c >= gc && back.size() < skip; --c)
          if (listed(mask, {r, c})) back.push_back({r, c});
    cells.assign(back.rbegin(), back.rend());
    for (int gc = c0; gc < cols; gc += tw) {
      // Past the block, only to finish the packet that holds its last cell.
      if (gc >= c1 && cells.size() % std::size_t(g) == 0) break;
      for (int r = row0; r < row0 + h; ++r)
        for (int c = gc; c < std::min(cols, gc + tw); ++c)
          if (listed(mask, {r, c}) && (gc < c1 || cells.size() % std::size_t(g) != 0))
            cells.push_back({r, c});
    }
  }

  // Casts the cells [c0, c1) of table rows [row0, row0 + h) (h <= tile_rows) into out (h rows of
  // c1 - c0 cells, theta innermost).
  template <class T>
  void cast_band(int row0, int h, int c0, int c1, std::size_t before,
                 const std::vector<std::uint8_t>& mask, T* out) {
    const core::GridGeometry& tg = lattice.geometry;
    const int A = opt.angle_count, w = c1 - c0;
    const int g = scene && opt.packets ? opt.packets->cells_per_call() : 16;
    std::fill(out, out + std::size_t(h) * std::size_t(w) * std::size_t(A), T(0));
    std::vector<core::CellIndex> cells;
    list_block(mask, row0, h, c0, c1, before, g, cells);
    auto store = [&](core::CellIndex c, int k, double r) {
      if (mask[tg.linear(c)])
        out[(std::size_t(c.row - row0) * std::size_t(w) + std::size_t(c.col - c0)) * A + k] =
            encode<T>(r);
    };
    auto outside = [&](core::CellIndex c) { return c.col < c0 || c.col >= c1; };
    std::uint64_t n_settled = 0;
    auto settle = [&](core::Vec2 o, core::Vec2 d, double r) {
      if (r != kUnsettled) return r;
      ++n_settled;
      return exact(o, d);
    };
    const int n = int(cells.size());
    std::uint64_t n_cast = 0;  // the block's own cells: a straddling packet counts once in all
    for (core::CellIndex c : cells) n_cast += !outside(c);
    if (!scene) {
      for (core::CellIndex c : cells) {
        if (outside(c)) continue;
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
          if (!outside(cells[i0 + i]))
            for (int k = 0; k < A; ++k)
              store(cells[i0 + i], k, settle(origins[i], dirs[k], r[std::size_t(k) * 16 + i]));
      }
    } else {
      std::vector<core::Vec2> origins(static_cast<std::size_t>(g));
      std::vector<double> r(std::size_t(A) * std::size_t(g));
      for (int i0 = 0; i0 < n; i0 += g) {
        const int m = std::min(g, n - i0);
        for (int i = 0; i < m; ++i) origins[std::size_t(i)] = tg.cell_center(cells[i0 + i]);
        opt.packets->cast(*scene, std::span(cells).subspan(std::size_t(i0), std::size_t(m)),
                          std::span(origins).first(std::size_t(m)), dirs, opt.max_range_m,
                          r.data());
        for (int i = 0; i < m; ++i)
          if (!outside(cells[i0 + i]))
            for (int k = 0; k < A; ++k)
              store(cells[i0 + i], k,
                    settle(origins[std::size_t(i)], dirs[k],
                           r[std::size_t(i) * std::size_t(A) + std::size_t(k)]));
      }
    }
    rays += n_cast * std::uint64_t(A);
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
  cast_block(row0, n, 0, meta_.geometry.cols(), out);
}

void TableCaster::count_listed_to(int row0, int h, int col0) {
  // Blocks come left to right along a band (cast_table): the count carries on from the last
  // block's end instead of recounting from column 0 (quadratic in the width).
  if (row0 != prefix_row0_ || h != prefix_rows_ || col0 < prefix_col_) {
    prefix_row0_ = row0;
    prefix_rows_ = h;
    prefix_col_ = 0;
    prefix_.assign(std::size_t(h + impl_->opt.tile_rows - 1) / std::size_t(impl_->opt.tile_rows),
                   0);
  }
  const int cols = meta_.geometry.cols(), th = impl_->opt.tile_rows;
  for (std::size_t b = 0; b < prefix_.size(); ++b)
    for (int r = row0 + int(b) * th; r < std::min(row0 + h, row0 + (int(b) + 1) * th); ++r) {
      const std::uint8_t* m = mask_.data() + std::size_t(r) * std::size_t(cols);
      prefix_[b] += std::size_t(std::count(m + prefix_col_, m + col0, std::uint8_t(1)));
    }
  prefix_col_ = col0;
}

void TableCaster::cast_block(int row0, int n, int col0, int ncols, void* out) {
  if (row0 < 0 || n < 0 || row0 + n > meta_.geometry.rows())
    core::fail("rows [", row0, ", ", row0 + n, ") outside the table's ", meta_.geometry.rows(),
               " rows");
  const int cols = meta_.geometry.cols();
  const int tw = 16 / impl_->opt.tile_rows;
  if (col0 < 0 || ncols < 0 || col0 + ncols > cols || col0 % tw != 0)
    core::fail("columns [", col0, ", ", col0 + ncols, ") outside the table's ", cols,
               " columns or not starting at a packet tile's column (a multiple of ", tw, ")");
  const std::size_t A = meta_.angles.count();
  const std::size_t row_values = std::size_t(ncols) * A;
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
    const std::size_t bpr = meta_.bytes_per_range();
    for (int r = 0; r < n; ++r)
      std::memcpy(static_cast<std::uint8_t*>(out) + std::size_t(r) * row_values * bpr,
                  m.whole.get() +
                      ((std::size_t(row0 + r) * std::size_t(cols)) + std::size_t(col0)) * A * bpr,
                  row_values * bpr);
    return;
  }
  const int th = impl_->opt.tile_rows;
  const int bands = (n + th - 1) / th;
  count_listed_to(row0, n, col0);
  const bool all = impl_->scene && impl_->opt.packets && impl_->opt.packets->cast_blocked_cells();
  // One task per band of tile_rows rows: packets are formed within a band from the band alone,
  // so the output cannot depend on how TBB splits the range (nor on the column blocks:
  // list_block).
  tbb::parallel_for(
      tbb::blocked_range<int>(0, bands, 1), [&](const tbb::blocked_range<int>& range) {
        for (int b = range.begin(); b < range.end(); ++b) {
          const int r = b * th, h = std::min(th, n - r);
          const std::size_t before =
              all ? std::size_t(h) * std::size_t(col0) : prefix_[std::size_t(b)];
          if (meta_.encoding == artifacts::RangeEncoding::U16)
            impl_->cast_band(row0 + r, h, col0, col0 + ncols, before, mask_,
                             static_cast<std::uint16_t*>(out) + std::size_t(r) * row_values);
          else
            impl_->cast_band(row0 + r, h, col0, col0 + ncols, before, mask_,
                             static_cast<std::uint8_t*>(out) + std::size_t(r) * row_values);
        }
      });
  count_listed_to(row0, n, col0 + ncols);  // the next block along these rows starts here
}

int column_block_tiles(const artifacts::RayTableMeta& meta, const CastOptions& options) {
  if (meta.layout != artifacts::RayTableLayout::Compact)
    core::fail("column blocks are of a compact table's tiles");
  const int T = meta.tile_cells, slab = int(std::lcm(options.tile_rows, T));
  // Several bands per slab (tiles smaller than packet tiles) must reach the writer band after
  // band: the whole width then (a table of such small tiles is a test's).
  if (slab > T) return meta.tile_cols();
  // A block starts on a packet tile's column too (cast_block).
  const int unit = std::max(1, 16 / options.tile_rows / T);
  const std::size_t tile_col_bytes =
      std::size_t(slab) * std::size_t(T) * meta.angles.count() * meta.bytes_per_range();
  const int fit = int(std::min<std::size_t>(std::size_t(meta.tile_cols()),
                                            options.buffer_budget_bytes / 2 / tile_col_bytes));
  return std::min(meta.tile_cols(), std::max(unit, fit / unit * unit));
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
  std::vector<std::uint8_t> buf[2];
  std::future<void> pending;
  int which = 0;
  auto report = [&](int rows_done) {
    if (options.progress)
      options.progress({rows_done, rows, caster.rays_cast(),
                        std::chrono::duration<double>(Clock::now() - t0).count()});
  };
  if (meta.layout == artifacts::RayTableLayout::Compact) {
    // A slab of whole tile bands (and of packet tiles: no packet is cut by its edge), cast and
    // compressed in column blocks of whole tiles: the buffers hold two blocks (one cast while
    // the other is compressed and written), of a size set by the budget, not by the map's
    // width (a band of 64 rows was 1.8 GB at 20 000 columns in two slabs).
    const int T = meta.tile_cells, cols = meta.geometry.cols();
    const int slab = int(std::lcm(options.tile_rows, T));
    const int block = column_block_tiles(meta, options);
    const std::size_t tile_col_bytes =
        std::size_t(slab) * std::size_t(T) * meta.angles.count() * meta.bytes_per_range();
    buf[0].resize(tile_col_bytes * std::size_t(block));
    buf[1].resize(tile_col_bytes * std::size_t(block));
    for (int row0 = 0; row0 < rows; row0 += slab) {
      const int n = std::min(slab, rows - row0);
      for (int tc0 = 0; tc0 < meta.tile_cols(); tc0 += block) {
        const int tc1 = std::min(meta.tile_cols(), tc0 + block);
        const int c0 = tc0 * T, w = std::min(cols, tc1 * T) - c0;
        caster.cast_block(row0, n, c0, w, buf[which].data());
        if (pending.valid()) pending.get();
        pending =
            std::async(std::launch::async, [&, row0, n, tc0, tc1, w, data = buf[which].data()] {
              const std::size_t band_bytes =
                  std::size_t(T) * std::size_t(w) * meta.angles.count() * meta.bytes_per_range();
              for (int r = row0; r < row0 + n; r += T)
                writer.write_encoded_tiles(
                    r / T, tc0, tc1,
                    artifacts::encode_tile_block(meta, caster.cast_mask(), r / T, tc0, tc1,
                                                 data + std::size_t((r - row0) / T) * band_bytes));
            });
        which ^= 1;
      }
      report(row0 + n);
    }
  } else {
    // Slabs of about 8 MiB: big contiguous writes, little memory (two slabs in flight: one being
    // cast while the previous one is written). A multiple of the tile height, so that no packet
    // tile is cut by a slab boundary.
    const std::size_t th = std::size_t(options.tile_rows);
    const int slab = int(std::clamp<std::size_t>((std::size_t{8} << 20) / row_bytes / th * th, th,
                                                 std::size_t(rows)));
    buf[0].resize(row_bytes * std::size_t(slab));
    buf[1].resize(row_bytes * std::size_t(slab));
    for (int row0 = 0; row0 < rows; row0 += slab) {
      const int n = std::min(slab, rows - row0);
      caster.cast_rows(row0, n, buf[which].data());
      if (pending.valid()) pending.get();
      pending = std::async(std::launch::async, [&writer, row0, n, data = buf[which].data()] {
        writer.write_rows(row0, n, data);
      });
      which ^= 1;
      report(row0 + n);
    }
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
  s.buffer_bytes = buf[0].size() + buf[1].size();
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
