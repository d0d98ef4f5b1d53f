#include "floorcast/artifacts/ray_table.hpp"

#include <fcntl.h>
#include <sys/mman.h>
#include <sys/stat.h>
#include <unistd.h>
#include <zstd.h>

#include <algorithm>
#include <atomic>
#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <numbers>

#include "common.hpp"
#include "floorcast/artifacts/mapping_fault.hpp"
#include "floorcast/artifacts/navmesh.hpp"
#include "floorcast/core/atomic_file.hpp"
#include "floorcast/core/crc32c.hpp"
#include "floorcast/core/limits.hpp"

namespace floorcast::artifacts {

const char* to_string(RangeEncoding e) { return e == RangeEncoding::U16 ? "uint16" : "uint8"; }

RangeEncoding range_encoding_from_string(const std::string& s) {
  if (s == "uint16") return RangeEncoding::U16;
  if (s == "uint8") return RangeEncoding::U8;
  core::fail("range encoding '", s, "' is unknown: expected uint16 or uint8");
}

const char* to_string(RayTableLayout l) { return l == RayTableLayout::Dense ? "dense" : "compact"; }

RayTableLayout ray_table_layout_from_string(const std::string& s) {
  if (s == "dense") return RayTableLayout::Dense;
  if (s == "compact") return RayTableLayout::Compact;
  core::fail("layout '", s, "' is unknown: expected compact or dense");
}

void RayTableMeta::validate() const {
  if (layout == RayTableLayout::Dense && tile_cells != 0)
    core::fail("a dense table has no tiles (tile_cells ", tile_cells, ")");
  if (layout == RayTableLayout::Compact &&
      (tile_cells < kRaysMinTileCells || tile_cells > kRaysMaxTileCells ||
       (tile_cells & (tile_cells - 1)) != 0))
    core::fail("tile size ", tile_cells, " cells is not a power of two in ", kRaysMinTileCells,
               " .. ", kRaysMaxTileCells);
  core::limits::kMaxRange.check(max_range_m, "max_range_m");
  // A stored unit from 0.1 mm (finer than any table needs) to a 10 m cell (uint8 tables).
  static constexpr core::Quantity kRangeScale{"range scale", "m", 1e-4, 10.0, false};
  kRangeScale.check(range_scale_m, "range_scale_m");
  if (max_range_m < 2 * range_scale_m)
    core::fail("max range ", max_range_m, " m is less than two stored units of ", range_scale_m,
               " m: every range would read 0 or 1 unit");
  const double max_units = encoding == RangeEncoding::U16 ? 65535.0 : 255.0;
  if (max_range_m > range_scale_m * max_units * (1 + 1e-12))
    core::fail("max range ", max_range_m, " m does not fit ", to_string(encoding), " at ",
               range_scale_m, " m per unit (at most ", range_scale_m * max_units, " m)");
  if (!(std::abs(angles.angle0_rad()) <= 2 * std::numbers::pi))
    core::fail("angle0_rad ", angles.angle0_rad(), " is outside -2 pi .. 2 pi");
  if (module < -1 || module > kMaxModuleId)
    core::fail("module ", module, " is out of range -1 .. ", kMaxModuleId);
  if (geometry_source != "grid" && geometry_source != "polygons")
    core::fail("geometry source '", geometry_source, "' is unknown: expected grid or polygons");
  if (border != "wall" && border != "max-range")
    core::fail("border '", border, "' is unknown: expected wall or max-range");
  if (grid_sha256.size() != 64 || !std::all_of(grid_sha256.begin(), grid_sha256.end(), [](char c) {
        return (c >= '0' && c <= '9') || (c >= 'a' && c <= 'f');
      }))
    core::fail("grid_sha256 '", grid_sha256, "' is not a SHA-256 hex digest");
}

std::string RayTableMeta::canonical_text(std::size_t cast_cells, std::size_t block_cells) const {
  char buf[512];
  std::snprintf(buf, sizeof buf,
                "floorcast.rays/%d rows %d cols %d res %.17g origin %.17g %.17g angles %d angle0 "
                "%.17g max_range %.17g dtype %s scale %.17g module %d cast %zu block %zu\n",
                layout == RayTableLayout::Dense ? kRaysFormatVersion : kRaysCompactFormatVersion,
                geometry.rows(), geometry.cols(), geometry.resolution_m(), geometry.origin_m().x,
                geometry.origin_m().y, angles.count(), angles.angle0_rad(), max_range_m,
                to_string(encoding), range_scale_m, module, cast_cells, block_cells);
  std::string text = core::str_cat(buf, "grid ", grid_sha256, " geometry ", geometry_source,
                                   " border ", border, " generator ", generator, "\n");
  if (layout == RayTableLayout::Compact)
    text += core::str_cat("layout compact tile ", tile_cells, " zstd\n");
  return text;
}

// ---------------------------------------------------------------- writer

struct RayTableWriter::Impl {
  core::AtomicFile file;
  h5::File h5;
  h5::Handle dataset;
  int next_row = 0;
  // Dense: the block checksums, accumulated as rows stream in: cells_in_block of the current
  // block are in `crc`.
  std::vector<std::uint32_t> block_crc;
  std::uint32_t crc = 0;
  std::size_t cells_in_block = 0;
  // Compact: the next band to store, each tile's checksum (0 where none is stored), bytes stored.
  int next_band = 0, next_tile_col = 0;
  std::vector<std::uint32_t> tile_crc;
  std::uint64_t stored = 0;
  const std::vector<std::uint8_t>* mask = nullptr;  // the caller's, outliving the writer
  explicit Impl(const std::filesystem::path& target) : file(target) {}
};

namespace {
// Reserves the table's blocks on disk before the first row is cast: a full disk is then one
// clear error at the start, not a failed write an hour in, and every later write of HDF5 (rows,
// its metadata at close, also when the table is abandoned) lands in reserved space. HDF5's
// library shutdown crashed on a file whose close had failed for lack of space.
void reserve_space(const std::filesystem::path& target, const std::filesystem::path& temp,
                   h5::File& f, std::uint64_t end) {
  if (H5Fflush(f.id(), H5F_SCOPE_GLOBAL) < 0)
    core::fail(target.string(), ": writing failed: ", h5::last_error());
  const std::uint64_t slack = std::uint64_t{1} << 20;  // checksums and metadata at commit
  const int fd = ::open(temp.c_str(), O_WRONLY | O_CLOEXEC);
  if (fd < 0)
    core::fail(target.string(), ": cannot open ", temp.string(), ": ", std::strerror(errno));
  const int rc = ::fallocate(fd, FALLOC_FL_KEEP_SIZE, 0, off_t(end + slack)) == 0 ? 0 : errno;
  ::close(fd);
  if (rc != 0 && rc != EOPNOTSUPP && rc != ENOSYS)
    core::fail(target.string(), ": no room for the table (", (end + slack) >> 20,
               " MiB): ", std::strerror(rc));
}

hid_t mem_type(RangeEncoding e) {
  return e == RangeEncoding::U16 ? H5T_NATIVE_UINT16 : H5T_NATIVE_UINT8;
}

// Whether tile (tr, tc) of a compact table holds a cast cell.
bool tile_has_cast(const RayTableMeta& m, const std::uint8_t* mask, int tr, int tc) {
  const int t = m.tile_cells, rows = m.geometry.rows(), cols = m.geometry.cols();
  const int r1 = std::min(rows, (tr + 1) * t), c0 = tc * t, c1 = std::min(cols, (tc + 1) * t);
  for (int r = tr * t; r < r1; ++r) {
    const std::uint8_t* row = mask + std::size_t(r) * std::size_t(cols);
    for (int c = c0; c < c1; ++c)
      if (row[c]) return true;
  }
  return false;
}
}  // namespace

std::vector<EncodedTile> encode_tile_band(const RayTableMeta& m,
                                          const std::vector<std::uint8_t>& cast_mask, int band,
                                          const void* rows) {
  if (m.layout != RayTableLayout::Compact) core::fail("encode_tile_band: the table is not compact");
  return encode_tile_block(m, cast_mask, band, 0, m.tile_cols(), rows);
}

std::vector<EncodedTile> encode_tile_block(const RayTableMeta& m,
                                           const std::vector<std::uint8_t>& cast_mask, int band,
                                           int tile_col0, int tile_col1, const void* values) {
  if (m.layout != RayTableLayout::Compact)
    core::fail("encode_tile_block: the table is not compact");
  if (band < 0 || band >= m.tile_rows())
    core::fail("encode_tile_block: band ", band, " is outside the table's ", m.tile_rows());
  if (tile_col0 < 0 || tile_col0 > tile_col1 || tile_col1 > m.tile_cols())
    core::fail("encode_tile_block: tile columns [", tile_col0, ", ", tile_col1,
               ") outside the table's ", m.tile_cols());
  if (cast_mask.size() != m.geometry.cell_count())
    core::fail("encode_tile_block: cast mask has ", cast_mask.size(), " cells, expected ",
               m.geometry.cell_count());
  const int t = m.tile_cells, cols = m.geometry.cols();
  const int block_c0 = tile_col0 * t, block_cols = std::min(cols, tile_col1 * t) - block_c0;
  const int band_rows = std::min(t, m.geometry.rows() - band * t);
  const std::size_t cell_bytes = std::size_t(m.angles.count()) * m.bytes_per_range();
  const std::size_t tile_bytes = m.tile_bytes();
  std::vector<std::uint8_t> tile(tile_bytes);
  std::vector<EncodedTile> out;
  std::unique_ptr<ZSTD_CCtx, std::size_t (*)(ZSTD_CCtx*)> cctx(ZSTD_createCCtx(), ZSTD_freeCCtx);
  if (!cctx) core::fail("cannot create a zstd compression context");
  const auto* src = static_cast<const std::uint8_t*>(values);
  for (int tc = tile_col0; tc < tile_col1; ++tc) {
    if (!tile_has_cast(m, cast_mask.data(), band, tc)) continue;
    // Cells beyond the grid's last row or column pad the tile with zeros (HDF5 edge chunks
    // are full-size too).
    std::fill(tile.begin(), tile.end(), std::uint8_t(0));
    const int c0 = tc * t - block_c0, w = std::min(t, block_cols - c0);
    for (int r = 0; r < band_rows; ++r)
      std::memcpy(tile.data() + std::size_t(r) * std::size_t(t) * cell_bytes,
                  src + (std::size_t(r) * std::size_t(block_cols) + std::size_t(c0)) * cell_bytes,
                  std::size_t(w) * cell_bytes);
    EncodedTile e;
    e.index = std::size_t(band) * std::size_t(m.tile_cols()) + std::size_t(tc);
    e.crc32c = core::crc32c(tile.data(), tile_bytes);
    e.bytes.resize(ZSTD_compressBound(tile_bytes));
    const std::size_t n = ZSTD_compressCCtx(cctx.get(), e.bytes.data(), e.bytes.size(), tile.data(),
                                            tile_bytes, kRaysZstdLevel);
    if (ZSTD_isError(n)) core::fail("zstd failed on tile ", e.index, ": ", ZSTD_getErrorName(n));
    e.bytes.resize(n);
    e.bytes.shrink_to_fit();
    out.push_back(std::move(e));
  }
  return out;
}

RayTableWriter::RayTableWriter(std::filesystem::path target, RayTableMeta meta,
                               const std::vector<std::uint8_t>& cast_mask)
    : meta_(std::move(meta)) {
  meta_.validate();
  if (cast_mask.size() != meta_.geometry.cell_count())
    core::fail(target.string(), ": cast mask has ", cast_mask.size(), " cells, grid has ",
               meta_.geometry.cell_count());
  const bool compact = meta_.layout == RayTableLayout::Compact;
  impl_ = std::make_unique<Impl>(target);
  impl_->mask = &cast_mask;
  auto& f = impl_->h5;
  // Dense: page alignment lets the reader map /ranges directly (H5Pset_alignment). Compact: the
  // tiles are read, not mapped, and aligning each would pad it by 2 KiB on average.
  // No timestamps in object headers: a table is a function of its inputs, byte for byte.
  f = h5::File::create(impl_->file.temp_path(), target.string(), compact ? 0 : kRaysAlignment,
                       false);
  detail::write_header(f, kRaysFormat, compact ? kRaysCompactFormatVersion : kRaysFormatVersion,
                       meta_.generator);
  detail::write_geometry(f, meta_.geometry);
  f.set_int("angle_count", meta_.angles.count());
  f.set_double("angle0_rad", meta_.angles.angle0_rad());
  f.set_double("max_range_m", meta_.max_range_m);
  f.set_string("range_dtype", to_string(meta_.encoding));
  f.set_double("range_scale_m", meta_.range_scale_m);
  f.set_string("grid_sha256", meta_.grid_sha256);
  f.set_string("geometry_source", meta_.geometry_source);
  f.set_string("border", meta_.border);
  f.set_int("module", meta_.module);
  std::size_t cast = 0;
  for (std::uint8_t m : cast_mask) {
    if (m > 1) core::fail(target.string(), ": cast mask value ", int(m), ", expected 0 or 1");
    cast += m;
  }
  f.set_int("cast_cells", std::int64_t(cast));
  f.set_string("checksum", "crc32c");
  const std::size_t block_cells =
      compact ? std::size_t(meta_.tile_cells) * std::size_t(meta_.tile_cells) : kRaysBlockCells;
  f.set_int("checksum_block_cells", std::int64_t(block_cells));
  if (compact) {
    f.set_string("layout", "compact");
    f.set_int("tile_cells", meta_.tile_cells);
    f.set_string("compression", "zstd");
  }
  f.set_int("cast_mask_crc32c", core::crc32c(cast_mask.data(), cast_mask.size()));
  f.set_int("metadata_crc32c", core::crc32c(meta_.canonical_text(cast, block_cells)));
  const auto& g = meta_.geometry;
  f.write_dataset("/cast_mask", H5T_NATIVE_UINT8, {hsize_t(g.rows()), hsize_t(g.cols())},
                  cast_mask.data());

  const hsize_t dims[3] = {hsize_t(g.rows()), hsize_t(g.cols()), hsize_t(meta_.angles.count())};
  // Compact: HDF5 takes chunks larger than a fixed extent only when the extent may grow, so the
  // rows and columns are declared extensible (a grid smaller than a tile is one tile).
  const hsize_t maxdims[3] = {H5S_UNLIMITED, H5S_UNLIMITED, dims[2]};
  h5::Handle space(H5Screate_simple(3, dims, compact ? maxdims : nullptr), H5Sclose);
  h5::Handle dcpl(H5Pcreate(H5P_DATASET_CREATE), H5Pclose);
  H5Pset_obj_track_times(dcpl.get(), 0);
  if (compact) {
    h5::register_zstd_filter();
    const hsize_t chunk[3] = {hsize_t(meta_.tile_cells), hsize_t(meta_.tile_cells),
                              hsize_t(meta_.angles.count())};
    H5Pset_chunk(dcpl.get(), 3, chunk);
    const unsigned level = kRaysZstdLevel;
    if (H5Pset_filter(dcpl.get(), kH5ZstdFilterId, H5Z_FLAG_MANDATORY, 1, &level) < 0)
      core::fail(target.string(), ": cannot declare the zstd filter: ", h5::last_error());
    // Tiles not written are not stored; they read as the fill value 0, like cells not cast.
    H5Pset_alloc_time(dcpl.get(), H5D_ALLOC_TIME_INCR);
    impl_->tile_crc.assign(std::size_t(meta_.tile_rows()) * std::size_t(meta_.tile_cols()), 0);
  } else {
    H5Pset_layout(dcpl.get(), H5D_CONTIGUOUS);
    // Allocate now so the offset is fixed, and skip the fill pass: every row gets written.
    H5Pset_alloc_time(dcpl.get(), H5D_ALLOC_TIME_EARLY);
    H5Pset_fill_time(dcpl.get(), H5D_FILL_TIME_NEVER);
  }
  impl_->dataset = h5::Handle(H5Dcreate2(f.id(), "/ranges", mem_type(meta_.encoding), space.get(),
                                         H5P_DEFAULT, dcpl.get(), H5P_DEFAULT),
                              H5Dclose);
  if (impl_->dataset.get() < 0)
    core::fail(target.string(), ": cannot create /ranges: ", h5::last_error());
  // The compact size is not known before the tiles are compressed: no reservation (a full disk
  // fails the write that meets it).
  if (!compact)
    reserve_space(target, impl_->file.temp_path(), f,
                  std::uint64_t(H5Dget_offset(impl_->dataset.get())) + meta_.table_bytes());
}

RayTableWriter::~RayTableWriter() = default;

std::uint64_t RayTableWriter::stored_bytes() const {
  if (meta_.layout == RayTableLayout::Dense) return meta_.table_bytes();
  return impl_ ? impl_->stored : 0;
}

void RayTableWriter::write_encoded_band(int band, const std::vector<EncodedTile>& tiles) {
  write_encoded_tiles(band, 0, meta_.tile_cols(), tiles);
}

void RayTableWriter::write_encoded_tiles(int band, int tile_col0, int tile_col1,
                                         const std::vector<EncodedTile>& tiles) {
  if (!impl_) core::fail("ray table writer: already committed");
  if (meta_.layout != RayTableLayout::Compact)
    core::fail(impl_->h5.name(), ": encoded tiles given to a dense table");
  h5::quiet();
  Impl& m = *impl_;
  if (band != m.next_band || tile_col0 != m.next_tile_col || tile_col1 < tile_col0 ||
      tile_col1 > meta_.tile_cols())
    core::fail(m.h5.name(), ": tiles [", tile_col0, ", ", tile_col1, ") of band ", band,
               " written out of order (next is tile ", m.next_tile_col, " of band ", m.next_band,
               " of ", meta_.tile_rows(), ")");
  // The block must hold exactly the tiles with a cast cell, in order: a reader derives which
  // tiles are stored from the cast mask.
  std::size_t i = 0;
  for (int tc = tile_col0; tc < tile_col1; ++tc) {
    if (!tile_has_cast(meta_, m.mask->data(), band, tc)) continue;
    const std::size_t index = std::size_t(band) * std::size_t(meta_.tile_cols()) + std::size_t(tc);
    if (i >= tiles.size() || tiles[i].index != index || tiles[i].bytes.empty() ||
        tiles[i].bytes.size() > ZSTD_compressBound(meta_.tile_bytes()))
      core::fail(m.h5.name(), ": tile band ", band, " does not hold tile ", index,
                 " (it has cast cells) as its tile ", i);
    const EncodedTile& e = tiles[i++];
    const hsize_t offset[3] = {hsize_t(band) * hsize_t(meta_.tile_cells),
                               hsize_t(tc) * hsize_t(meta_.tile_cells), 0};
    if (H5Dwrite_chunk(m.dataset.get(), H5P_DEFAULT, 0, offset, e.bytes.size(), e.bytes.data()) < 0)
      core::fail(m.h5.name(), ": writing tile ", index, " failed: ", h5::last_error());
    m.tile_crc[index] = e.crc32c;
    m.stored += e.bytes.size();
  }
  if (i != tiles.size())
    core::fail(m.h5.name(), ": tiles [", tile_col0, ", ", tile_col1, ") of band ", band, " are ",
               tiles.size(), " tiles, expected ", i);
  m.next_tile_col = tile_col1;
  if (m.next_tile_col == meta_.tile_cols()) {
    m.next_tile_col = 0;
    ++m.next_band;
    m.next_row = std::min(meta_.geometry.rows(), m.next_band * meta_.tile_cells);
  }
}

void RayTableWriter::write_rows(int row0, int row_count, const void* values) {
  if (!impl_) core::fail("ray table writer: already committed");
  h5::quiet();  // rows may come from another thread (cast_table writes on one)
  if (row0 != impl_->next_row || row_count < 0 || row0 + row_count > meta_.geometry.rows())
    core::fail(impl_->h5.name(), ": rows ", row0, "..", row0 + row_count,
               " written out of order (next is ", impl_->next_row, " of ", meta_.geometry.rows(),
               ")");
  if (row_count == 0) return;
  const std::size_t row_bytes = std::size_t(meta_.geometry.cols()) *
                                std::size_t(meta_.angles.count()) * meta_.bytes_per_range();
  if (meta_.layout == RayTableLayout::Compact) {
    const int t = meta_.tile_cells;
    if (row_count % t != 0 && row0 + row_count != meta_.geometry.rows())
      core::fail(impl_->h5.name(), ": rows ", row0, "..", row0 + row_count,
                 " are not whole bands of ", t, " rows (the compact layout's tiles)");
    const auto* p = static_cast<const std::uint8_t*>(values);
    for (int r = row0; r < row0 + row_count; r += t)
      write_encoded_band(r / t, encode_tile_band(meta_, *impl_->mask, r / t,
                                                 p + std::size_t(r - row0) * row_bytes));
    return;
  }
  const hsize_t start[3] = {hsize_t(row0), 0, 0};
  const hsize_t count[3] = {hsize_t(row_count), hsize_t(meta_.geometry.cols()),
                            hsize_t(meta_.angles.count())};
  h5::Handle fspace(H5Dget_space(impl_->dataset.get()), H5Sclose);
  H5Sselect_hyperslab(fspace.get(), H5S_SELECT_SET, start, nullptr, count, nullptr);
  h5::Handle mspace(H5Screate_simple(3, count, nullptr), H5Sclose);
  if (H5Dwrite(impl_->dataset.get(), mem_type(meta_.encoding), mspace.get(), fspace.get(),
               H5P_DEFAULT, values) < 0)
    core::fail(impl_->h5.name(), ": writing rows ", row0, "..", row0 + row_count,
               " failed: ", h5::last_error());
  impl_->next_row += row_count;
  // Checksums of the blocks these rows fill, over the bytes as stored.
  const std::size_t cell_bytes = std::size_t(meta_.angles.count()) * meta_.bytes_per_range();
  std::size_t cells = std::size_t(row_count) * std::size_t(meta_.geometry.cols());
  const auto* p = static_cast<const std::uint8_t*>(values);
  Impl& m = *impl_;
  while (cells > 0) {
    const std::size_t n = std::min(cells, kRaysBlockCells - m.cells_in_block);
    m.crc = core::crc32c(p, n * cell_bytes, m.crc);
    p += n * cell_bytes;
    cells -= n;
    m.cells_in_block += n;
    if (m.cells_in_block == kRaysBlockCells) {
      m.block_crc.push_back(m.crc);
      m.crc = 0;
      m.cells_in_block = 0;
    }
  }
}

void RayTableWriter::commit() {
  if (!impl_) core::fail("ray table writer: already committed");
  if (impl_->next_row != meta_.geometry.rows())
    core::fail(impl_->h5.name(), ": only ", impl_->next_row, " of ", meta_.geometry.rows(),
               " rows were written");
  h5::quiet();
  Impl& m = *impl_;
  m.dataset.reset();
  if (meta_.layout == RayTableLayout::Compact) {
    m.h5.write_dataset("/tile_crc32c", H5T_NATIVE_UINT32,
                       {hsize_t(meta_.tile_rows()), hsize_t(meta_.tile_cols())}, m.tile_crc.data());
  } else {
    if (m.cells_in_block > 0) m.block_crc.push_back(m.crc);
    m.h5.write_dataset("/range_crc32c", H5T_NATIVE_UINT32, {hsize_t(m.block_crc.size())},
                       m.block_crc.data());
  }
  m.h5.close();
  impl_->file.commit();
  impl_.reset();
}

// ---------------------------------------------------------------- reader

// The mapping and what verifies it. On the heap, so the view's pointers survive moves.
struct RayTable::Guard final : BlockCheck {
  std::string path;
  int fd = -1;
  void* map = nullptr;
  std::size_t map_len = 0;
  const std::uint8_t* base = nullptr;  // /ranges in the mapping
  std::uint64_t end_offset = 0;        // the file must hold at least this many bytes
  std::size_t cell_bytes = 0, cells = 0, block_cells = 1;
  unsigned block_shift = 0;
  std::uint32_t max_raw = 0;  // ceil(max range / scale): no stored value may exceed it
  bool u16 = true;
  std::vector<std::uint32_t> crc;
  std::unique_ptr<std::atomic<std::uint8_t>[]> verified;
  int fault_slot = -1;

  ~Guard() override {
    fault_registry::unregister_mapping(fault_slot);
    if (map) ::munmap(map, map_len);
    if (fd >= 0) ::close(fd);
  }

  void verify_block(std::size_t b) const override {
    if (b >= crc.size()) core::fail(path, ": block ", b, " is outside the table's ", crc.size());
    const std::size_t c0 = b * block_cells, c1 = std::min(cells, c0 + block_cells);
    // The file must still hold the block: a table overwritten in place shrinks first (cp
    // truncates), and reading a page past the end would be SIGBUS.
    struct stat st {};
    if (::fstat(fd, &st) != 0 || std::uint64_t(st.st_size) < end_offset)
      core::fail(path, ": the file was truncated or overwritten in place while mapped (",
                 st.st_size, " bytes, the table needs ", end_offset,
                 "): replace tables by rename, never by cp over them");
    const std::uint8_t* p = base + c0 * cell_bytes;
    const std::size_t n = (c1 - c0) * cell_bytes;
    if (core::crc32c(p, n) != crc[b])
      core::fail(path, ": ranges of cells ", c0, " .. ", c1 - 1, " (checksum block ", b,
                 ") do not match their CRC-32C: the table is corrupt or was modified; rebuild "
                 "it (make floors)");
    std::uint32_t top = 0;
    if (u16) {
      const auto* v = reinterpret_cast<const std::uint16_t*>(p);
      for (std::size_t i = 0; i < n / 2; ++i) top = std::max<std::uint32_t>(top, v[i]);
    } else {
      for (std::size_t i = 0; i < n; ++i) top = std::max<std::uint32_t>(top, p[i]);
    }
    if (top > max_raw)
      core::fail(path, ": cells ", c0, " .. ", c1 - 1, " hold a stored range of ", top,
                 " units, beyond the max range's ", max_raw, ": corrupt table; rebuild it");
    verified[b].store(1, std::memory_order_release);
  }
};

RayTable::RayTable() = default;

RayTable::RayTable(RayTable&& o) noexcept { *this = std::move(o); }

RayTable& RayTable::operator=(RayTable&& o) noexcept {
  if (this != &o) {
    view_.reset();
    guard_.reset();
    tiles_.reset();
    path_ = std::move(o.path_);
    meta_ = std::move(o.meta_);
    // The view's pointers stay valid: the guard (mapping, flags) moves as a pointer, and a
    // moved vector keeps its buffer.
    cast_mask_ = std::move(o.cast_mask_);
    guard_ = std::move(o.guard_);
    tiles_ = std::move(o.tiles_);
    view_ = o.view_;
    o.view_.reset();
  }
  return *this;
}

RayTable::~RayTable() {
  view_.reset();
  guard_.reset();
  tiles_.reset();
}

std::size_t RayTable::block_count() const {
  if (tiles_) return tiles_->stored_tiles();
  return guard_ ? guard_->crc.size() : 0;
}

std::uint64_t RayTable::stored_bytes() const {
  return tiles_ ? tiles_->compressed_bytes() : meta_.table_bytes();
}

std::size_t RayTable::warm(core::Vec2 centre_m, double radius_m) const {
  if (!std::isfinite(centre_m.x) || !std::isfinite(centre_m.y) || !(radius_m >= 0.0) ||
      !std::isfinite(radius_m))
    core::fail(path_.string(), ": warm-up around (", centre_m.x, ", ", centre_m.y, ") radius ",
               radius_m, " m: expected a finite point and radius");
  const core::GridGeometry& g = meta_.geometry;
  const double res = g.resolution_m();
  const core::Vec2 o = g.origin_m();
  // The box of cells the disc overlaps, clipped to the grid (a point off the map warms nothing).
  const auto lo = [&](double v, double origin, int n) {
    return int(std::clamp(std::floor((v - radius_m - origin) / res), 0.0, double(n)));
  };
  const auto hi = [&](double v, double origin, int n) {
    return int(std::clamp(std::floor((v + radius_m - origin) / res) + 1.0, 0.0, double(n)));
  };
  const int r0 = lo(centre_m.y, o.y, g.rows()), r1 = hi(centre_m.y, o.y, g.rows());
  const int c0 = lo(centre_m.x, o.x, g.cols()), c1 = hi(centre_m.x, o.x, g.cols());
  if (r0 >= r1 || c0 >= c1) return 0;
  const RayTableView& v = *view_;
  if (tiles_) {
    const int t = meta_.tile_cells;
    const std::uint64_t before = tiles_->loads();
    std::size_t budget = tiles_->slot_count() - 1;
    for (int tr = r0 / t; tr <= (r1 - 1) / t; ++tr)
      for (int tc = c0 / t; tc <= (c1 - 1) / t && budget > 0; ++tc) {
        const std::size_t tile = std::size_t(tr) * std::size_t(meta_.tile_cols()) + std::size_t(tc);
        if (tiles_->extents()[tile].bytes == 0) continue;
        v.raw(g.linear({tr * t, tc * t}), 0);
        --budget;
      }
    return std::size_t(tiles_->loads() - before);
  }
  const std::size_t before = verified_block_count();
  // Blocks are runs of kRaysBlockCells cells in row-major order: one lookup per block a row of
  // the box crosses.
  for (int r = r0; r < r1; ++r) {
    for (int c = c0; c < c1; c += int(kRaysBlockCells)) v.raw(g.linear({r, c}), 0);
    v.raw(g.linear({r, c1 - 1}), 0);
  }
  return verified_block_count() - before;
}

std::size_t RayTable::verified_block_count() const {
  if (tiles_) return tiles_->checked_count();
  std::size_t n = 0;
  for (std::size_t b = 0; b < block_count(); ++b)
    n += guard_->verified[b].load(std::memory_order_relaxed);
  return n;
}

void RayTable::verify_all() const {
  if (tiles_) return tiles_->verify_all();
  for (std::size_t b = 0; b < block_count(); ++b)
    if (guard_->verified[b].load(std::memory_order_acquire) == 0) guard_->verify_block(b);
}

namespace {
std::string short_hash(const std::string& h) { return h.substr(0, 12); }

// An integer attribute as a value of [lo, hi], checked before it is narrowed (a module of
// 2^32 + 3 must not become 3).
std::int64_t int_in(const h5::File& f, const char* attr, std::int64_t lo, std::int64_t hi) {
  const std::int64_t v = f.get_int(attr);
  if (v < lo || v > hi)
    core::fail(f.name(), ": attribute ", attr, " = ", v, " is out of range ", lo, " .. ", hi);
  return v;
}
// The compact table's tile index: for each tile, where its zstd frame is (HDF5's chunk index,
// read once here so that no HDF5 call is made after open) and its checksum. A tile is stored
// exactly when it holds a cast cell; every stored one must lie inside the file and be no larger
// than zstd's bound for a tile.
std::vector<TileExtent> read_tile_index(const h5::File& f, hid_t ds, const RayTableMeta& m,
                                        const std::vector<std::uint8_t>& mask) {
  const std::size_t n = std::size_t(m.tile_rows()) * std::size_t(m.tile_cols());
  std::vector<std::uint32_t> crc(n);
  f.read_dataset("/tile_crc32c", H5T_NATIVE_UINT32, crc.data());
  hsize_t file_size = 0;
  H5Fget_filesize(f.id(), &file_size);
  const std::uint64_t bound = ZSTD_compressBound(m.tile_bytes());
  std::vector<TileExtent> ext(n);
  std::size_t stored = 0;
  for (int tr = 0; tr < m.tile_rows(); ++tr)
    for (int tc = 0; tc < m.tile_cols(); ++tc) {
      const std::size_t i = std::size_t(tr) * std::size_t(m.tile_cols()) + std::size_t(tc);
      if (!tile_has_cast(m, mask.data(), tr, tc)) {
        if (crc[i] != 0)
          core::fail(f.name(), ": tile ", i, " holds no cast cell but has a checksum");
        continue;
      }
      const hsize_t offset[3] = {hsize_t(tr) * hsize_t(m.tile_cells),
                                 hsize_t(tc) * hsize_t(m.tile_cells), 0};
      unsigned filter_mask = 0;
      haddr_t addr = HADDR_UNDEF;
      hsize_t size = 0;
      if (H5Dget_chunk_info_by_coord(ds, offset, &filter_mask, &addr, &size) < 0 ||
          addr == HADDR_UNDEF)
        core::fail(f.name(), ": tile ", i, " (rows ", offset[0], ", cols ", offset[1],
                   ") holds cast cells but is not stored: incomplete file; rebuild it");
      if (filter_mask != 0)
        core::fail(f.name(), ": tile ", i, " skips the zstd filter (mask ", filter_mask, ")");
      if (size == 0 || size > bound)
        core::fail(f.name(), ": tile ", i, " is ", size, " bytes, expected 1 .. ", bound,
                   " (zstd's bound for a tile of ", m.tile_bytes(), ")");
      if (std::uint64_t(addr) > file_size || size > file_size - std::uint64_t(addr))
        core::fail(f.name(), ": tile ", i, " points outside the file (", size, " bytes at ", addr,
                   ", the file has ", file_size, ")");
      ext[i] = {std::uint64_t(addr), std::uint32_t(size), crc[i]};
      ++stored;
    }
  hsize_t chunks = 0;
  h5::Handle space(H5Dget_space(ds), H5Sclose);
  if (H5Dget_num_chunks(ds, space.get(), &chunks) < 0 || chunks != stored)
    core::fail(f.name(), ": /ranges stores ", chunks, " tiles, the cast mask names ", stored);
  return ext;
}
}  // namespace

RayTable RayTable::open(const std::filesystem::path& path, const RayTableExpectation& expect,
                        std::size_t tile_cache_bytes) {
  RayTable t;
  t.path_ = path;
  auto g = std::make_unique<Guard>();
  g->path = path.string();
  haddr_t offset = HADDR_UNDEF;
  std::vector<TileExtent> extents;  // compact
  {
    auto f = h5::File::open_read(path);
    // Format 2 is the dense layout, 3 the compact one; check_header names any other as stale.
    if (!f.has_attr("format"))
      core::fail(f.name(), ": not a floorcast artifact (no 'format' attribute); expected ",
                 kRaysFormat);
    const bool compact = f.get_string("format") == kRaysFormat && f.has_attr("format_version") &&
                         f.get_int("format_version") == kRaysCompactFormatVersion;
    detail::check_header(f, kRaysFormat, compact ? kRaysCompactFormatVersion : kRaysFormatVersion,
                         "raycast-gen; make floors");
    RayTableMeta m;
    m.geometry = detail::read_geometry(f);
    const auto angle_count = int_in(f, "angle_count", 1, core::AngleBins::kMaxCount);
    m.angles = core::AngleBins(int(angle_count), f.get_double("angle0_rad"));
    m.max_range_m = f.get_double("max_range_m");
    m.encoding = [&] {
      try {
        return range_encoding_from_string(f.get_string("range_dtype"));
      } catch (const core::Error& e) {
        core::fail(f.name(), ": ", e.what());
      }
    }();
    m.range_scale_m = f.get_double("range_scale_m");
    m.grid_sha256 = f.get_string("grid_sha256");
    m.geometry_source = f.get_string("geometry_source");
    m.border = f.get_string("border");
    m.generator = f.get_string("generator");
    m.module = int(int_in(f, "module", -1, kMaxModuleId));
    if (compact) {
      if (f.get_string("layout") != "compact")
        core::fail(f.name(), ": format 3 with layout '", f.get_string("layout"),
                   "', expected compact");
      if (f.get_string("compression") != "zstd")
        core::fail(f.name(), ": compression '", f.get_string("compression"), "', expected zstd");
      m.layout = RayTableLayout::Compact;
      m.tile_cells = int(int_in(f, "tile_cells", kRaysMinTileCells, kRaysMaxTileCells));
    }
    try {
      m.validate();
    } catch (const core::Error& e) {
      core::fail(f.name(), ": ", e.what());
    }
    const std::size_t cells = m.geometry.cell_count();
    const auto cast_cells = std::size_t(int_in(f, "cast_cells", 0, std::int64_t(cells)));
    if (f.get_string("checksum") != "crc32c")
      core::fail(f.name(), ": attribute checksum is '", f.get_string("checksum"),
                 "', expected crc32c");
    const auto block_cells =
        std::size_t(int_in(f, "checksum_block_cells", 1, std::int64_t(kRaysMaxBlockCells)));
    if ((block_cells & (block_cells - 1)) != 0)
      core::fail(f.name(), ": attribute checksum_block_cells = ", block_cells,
                 " is not a power of two");
    if (compact && block_cells != std::size_t(m.tile_cells) * std::size_t(m.tile_cells))
      core::fail(f.name(), ": attribute checksum_block_cells = ", block_cells,
                 ", expected one tile's ", m.tile_cells * m.tile_cells, " cells");

    const auto mask_shape = f.dataset_shape("/cast_mask", H5T_INTEGER, 1, 2);
    if (mask_shape[0] != hsize_t(m.geometry.rows()) || mask_shape[1] != hsize_t(m.geometry.cols()))
      core::fail(f.name(), ": /cast_mask is ", mask_shape[0], " x ", mask_shape[1], ", expected ",
                 m.geometry.rows(), " x ", m.geometry.cols());
    h5::Handle ds =
        compact ? f.open_filtered_dataset("/ranges", kH5ZstdFilterId) : f.open_dataset("/ranges");
    {
      h5::Handle space(H5Dget_space(ds.get()), H5Sclose);
      hsize_t shape[3] = {0, 0, 0};
      if (H5Sget_simple_extent_ndims(space.get()) != 3)
        core::fail(f.name(), ": /ranges has rank ", H5Sget_simple_extent_ndims(space.get()),
                   ", expected 3");
      H5Sget_simple_extent_dims(space.get(), shape, nullptr);
      if (shape[0] != hsize_t(m.geometry.rows()) || shape[1] != hsize_t(m.geometry.cols()) ||
          shape[2] != hsize_t(m.angles.count()))
        core::fail(f.name(), ": /ranges is ", shape[0], " x ", shape[1], " x ", shape[2],
                   ", expected ", m.geometry.rows(), " x ", m.geometry.cols(), " x ",
                   m.angles.count());
    }
    h5::Handle type(H5Dget_type(ds.get()), H5Tclose);
    const hid_t native = m.encoding == RangeEncoding::U16 ? H5T_NATIVE_UINT16 : H5T_NATIVE_UINT8;
    if (H5Tequal(type.get(), native) <= 0)
      core::fail(f.name(), ": /ranges is not stored as native ", to_string(m.encoding),
                 " (byte order or sign differ): it cannot be ", compact ? "read" : "mapped");
    h5::Handle dcpl(H5Dget_create_plist(ds.get()), H5Pclose);
    std::size_t blocks = 0;
    if (compact) {
      hsize_t chunk[3] = {0, 0, 0};
      if (H5Pget_chunk(dcpl.get(), 3, chunk) != 3 || chunk[0] != hsize_t(m.tile_cells) ||
          chunk[1] != hsize_t(m.tile_cells) || chunk[2] != hsize_t(m.angles.count()))
        core::fail(f.name(), ": /ranges is not chunked in tiles of ", m.tile_cells, " x ",
                   m.tile_cells, " x ", m.angles.count());
      const auto crc_shape = f.dataset_shape("/tile_crc32c", H5T_INTEGER, 4, 2);
      if (crc_shape[0] != hsize_t(m.tile_rows()) || crc_shape[1] != hsize_t(m.tile_cols()))
        core::fail(f.name(), ": /tile_crc32c is ", crc_shape[0], " x ", crc_shape[1],
                   ", expected one checksum per tile, ", m.tile_rows(), " x ", m.tile_cols());
    } else {
      if (H5Pget_layout(dcpl.get()) != H5D_CONTIGUOUS)
        core::fail(f.name(),
                   ": /ranges is chunked: it cannot be mapped (rebuild with raycast-gen)");
      // Unfiltered data cannot be larger than the file: refuse before anything is sized from it.
      hsize_t file_size = 0;
      H5Fget_filesize(f.id(), &file_size);
      if (std::uint64_t(m.table_bytes()) > std::uint64_t(file_size))
        core::fail(f.name(), ": dataset /ranges declares ", m.table_bytes(),
                   " bytes, more than the file's ", file_size);
      blocks = (cells + block_cells - 1) / block_cells;
      const auto crc_shape = f.dataset_shape("/range_crc32c", H5T_INTEGER, 4, 1);
      if (crc_shape[0] != blocks)
        core::fail(f.name(), ": /range_crc32c has ", crc_shape[0], " checksums, expected ", blocks,
                   " (one per ", block_cells, " cells)");
      offset = H5Dget_offset(ds.get());
      if (offset == HADDR_UNDEF)
        core::fail(f.name(), ": /ranges has no storage allocated (incomplete file)");
    }

    t.cast_mask_.resize(cells);
    f.read_dataset("/cast_mask", H5T_NATIVE_UINT8, t.cast_mask_.data());
    std::size_t cast = 0;
    for (std::size_t i = 0; i < cells; ++i) {
      if (t.cast_mask_[i] > 1)
        core::fail(f.name(), ": /cast_mask of cell ", i, " is ", int(t.cast_mask_[i]),
                   ", expected 0 or 1");
      cast += t.cast_mask_[i];
    }
    if (cast != cast_cells)
      core::fail(f.name(), ": /cast_mask has ", cast, " cells cast, attribute cast_cells says ",
                 cast_cells);
    // After the specific checks above, the checksum of all attributes: any other lie.
    const auto meta_crc = std::uint32_t(int_in(f, "metadata_crc32c", 0, 0xFFFFFFFFll));
    if (core::crc32c(m.canonical_text(cast_cells, block_cells)) != meta_crc)
      core::fail(f.name(),
                 ": the attributes do not match metadata_crc32c: corrupt or edited "
                 "(an origin, a resolution or a range scale that changed would move "
                 "every range); rebuild it (make floors)");
    if (core::crc32c(t.cast_mask_.data(), cells) !=
        std::uint32_t(int_in(f, "cast_mask_crc32c", 0, 0xFFFFFFFFll)))
      core::fail(f.name(), ": /cast_mask does not match cast_mask_crc32c: corrupt; rebuild it");
    if (compact) {
      extents = read_tile_index(f, ds.get(), m, t.cast_mask_);
    } else {
      g->crc.resize(blocks);
      f.read_dataset("/range_crc32c", H5T_NATIVE_UINT32, g->crc.data());
      g->cells = cells;
      g->block_cells = block_cells;
      while ((std::size_t{1} << g->block_shift) < block_cells) ++g->block_shift;
    }
    t.meta_ = std::move(m);
  }
  const RayTableMeta& m = t.meta_;

  if (expect.grid_sha256 && *expect.grid_sha256 != m.grid_sha256)
    throw core::StaleArtifactError(
        core::str_cat(path.string(), ": was cast from grid ", short_hash(m.grid_sha256),
                      "…, but the grid is now ", short_hash(*expect.grid_sha256),
                      "…: rebuild it with raycast-gen"));
  if (expect.geometry && !(*expect.geometry == m.geometry))
    throw core::StaleArtifactError(
        core::str_cat(path.string(), ": its grid geometry (", m.geometry.rows(), " x ",
                      m.geometry.cols(), " at ", m.geometry.resolution_m(),
                      " m) differs from the expected one: rebuild it with raycast-gen"));
  if (expect.angle_count && *expect.angle_count != m.angles.count())
    throw core::StaleArtifactError(core::str_cat(
        path.string(), ": has ", m.angles.count(), " angles, expected ", *expect.angle_count,
        ": rebuild it with raycast-gen --angles ", *expect.angle_count));

  const auto max_raw = std::uint32_t(std::ceil(m.max_range_m / m.range_scale_m * (1 - 1e-12)));
  if (m.layout == RayTableLayout::Compact) {
    TileCache::Layout l;
    l.rows = m.geometry.rows();
    l.cols = m.geometry.cols();
    l.tile_cells = m.tile_cells;
    l.cell_bytes = std::size_t(m.angles.count()) * m.bytes_per_range();
    l.u16 = m.encoding == RangeEncoding::U16;
    l.max_raw = max_raw;
    t.tiles_ = std::make_unique<TileCache>(path.string(), l, std::move(extents), tile_cache_bytes);
    t.view_.emplace(m.geometry, m.angles, m.range_scale_m, m.max_range_m, t.tiles_.get(),
                    t.cast_mask_.data());
    return t;
  }

  g->fd = ::open(path.c_str(), O_RDONLY | O_CLOEXEC);
  if (g->fd < 0) core::fail(path.string(), ": cannot open: ", std::strerror(errno));
  struct stat st {};
  if (::fstat(g->fd, &st) != 0) core::fail(path.string(), ": cannot stat");
  const std::size_t bytes = m.table_bytes();
  g->end_offset = std::uint64_t(offset) + bytes;
  if (g->end_offset > std::uint64_t(st.st_size))
    core::fail(path.string(), ": truncated: /ranges needs ", bytes, " bytes at offset ", offset,
               " but the file has ", st.st_size);
  const std::size_t page = std::size_t(::sysconf(_SC_PAGESIZE));
  const std::size_t map_off = std::size_t(offset) / page * page;
  const std::size_t skew = std::size_t(offset) - map_off;
  g->map_len = bytes + skew;
  void* map = ::mmap(nullptr, g->map_len, PROT_READ, MAP_SHARED, g->fd, off_t(map_off));
  if (map == MAP_FAILED) core::fail(path.string(), ": mmap failed: ", std::strerror(errno));
  g->map = map;
  g->fault_slot = fault_registry::register_mapping(map, g->map_len, g->path.c_str());
  g->base = static_cast<const std::uint8_t*>(map) + skew;
  g->u16 = m.encoding == RangeEncoding::U16;
  g->cell_bytes = std::size_t(m.angles.count()) * m.bytes_per_range();
  g->max_raw = max_raw;
  g->verified = std::make_unique<std::atomic<std::uint8_t>[]>(g->crc.size());
  for (std::size_t b = 0; b < g->crc.size(); ++b) g->verified[b].store(0);
  if (m.encoding == RangeEncoding::U16)
    t.view_.emplace(m.geometry, m.angles, m.range_scale_m, m.max_range_m,
                    reinterpret_cast<const std::uint16_t*>(g->base), t.cast_mask_.data());
  else
    t.view_.emplace(m.geometry, m.angles, m.range_scale_m, m.max_range_m, g->base,
                    t.cast_mask_.data());
  t.view_->check_blocks_on_first_touch(g.get(), g->verified.get(), g->block_shift);
  t.guard_ = std::move(g);
  return t;
}

}  // namespace floorcast::artifacts
