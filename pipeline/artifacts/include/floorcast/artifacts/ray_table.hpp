#pragma once
// The ray table artifact (rays.h5): for every cell of a grid and every angle bin, the range
// from the cell's centre to the nearest obstacle, in a dataset /ranges of shape
// [rows][cols][angle_count] (theta innermost, so one cell's ranges are one contiguous run).
// Two layouts (docs/formats.md#raysh5):
// - dense (format 2): /ranges contiguous and page-aligned, mapped read-only by the runtime;
// - compact (format 3): /ranges chunked in tiles of tile_cells x tile_cells cells, only the
//   tiles holding a cast cell stored, each a zstd frame (HDF5 filter 32015), read by the runtime
//   into a TileCache with no HDF5 call per lookup.
#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "floorcast/artifacts/ray_table_view.hpp"
#include "floorcast/core/angle_bins.hpp"
#include "floorcast/core/geometry.hpp"

namespace floorcast::artifacts {

// uint16: range = value * range_scale_m (default 1 mm, so up to 65.535 m).
// uint8:  range = value * range_scale_m with range_scale_m = the cell size (255 cells: 12.75 m
//         at 5 cm), half the memory.
enum class RangeEncoding { U16, U8 };

enum class RayTableLayout { Dense, Compact };
const char* to_string(RayTableLayout l);  // "dense" | "compact"
RayTableLayout ray_table_layout_from_string(const std::string& s);

const char* to_string(RangeEncoding e);
RangeEncoding range_encoding_from_string(const std::string& s);  // "uint16" | "uint8"

struct RayTableMeta {
  core::GridGeometry geometry{1, 1, 1.0};
  core::AngleBins angles{360};
  double max_range_m = 12.0;
  RangeEncoding encoding = RangeEncoding::U16;
  double range_scale_m = 0.001;  // metres per stored unit
  std::string grid_sha256;       // content_sha256() of the grid it was cast from (its identity)
  std::string geometry_source = "grid";  // "grid" (cell boundaries) or "polygons"
  std::string border = "wall";           // "wall" or "max-range"
  std::string generator;                 // e.g. "raycast-gen 0.1.0"
  int module = -1;
  RayTableLayout layout = RayTableLayout::Dense;
  int tile_cells = 0;  // compact: side of a tile in cells (kRaysTileCells); dense: 0

  std::size_t bytes_per_range() const { return encoding == RangeEncoding::U16 ? 2 : 1; }
  std::size_t entry_count() const { return geometry.cell_count() * std::size_t(angles.count()); }
  std::size_t table_bytes() const { return entry_count() * bytes_per_range(); }
  // Compact: tiles per row and per column of tiles, and a tile's decompressed bytes.
  int tile_cols() const { return (geometry.cols() + tile_cells - 1) / tile_cells; }
  int tile_rows() const { return (geometry.rows() + tile_cells - 1) / tile_cells; }
  std::size_t tile_bytes() const {
    return std::size_t(tile_cells) * std::size_t(tile_cells) * std::size_t(angles.count()) *
           bytes_per_range();
  }
  // Throws unless every field is physically plausible and consistent (core::limits): the max
  // range 1 cm .. 1 km, the scale 0.1 mm .. 10 m with at least two units below the max range
  // and the max range within the encoding's reach, bin 0 within one turn, the module
  // -1 .. kMaxModuleId, the strings known values, the grid hash a SHA-256 hex digest.
  void validate() const;
  // The metadata as exact text (17 significant digits), what metadata_crc32c covers.
  std::string canonical_text(std::size_t cast_cells, std::size_t block_cells) const;
};

inline constexpr const char* kRaysFormat = "floorcast.rays";
// 2: block checksums (/range_crc32c), cast_mask_crc32c, metadata_crc32c.
inline constexpr int kRaysFormatVersion = 2;
inline constexpr std::size_t kRaysAlignment = 4096;
// Cells per checksum block as written: 1024 cells = 720 KiB at 360 bins of uint16, about 0.1 ms
// of CRC-32C on first touch (docs/performance.md "Table integrity"). A power of two, so a
// lookup finds its block with a shift.
inline constexpr std::size_t kRaysBlockCells = 1024;
inline constexpr std::size_t kRaysMaxBlockCells = std::size_t{1} << 20;
// 3: the compact layout (the dense one stays format 2, byte for byte).
inline constexpr int kRaysCompactFormatVersion = 3;
// The compact layout's tile side as written: 64 x 64 cells (2.8 MiB at 360 bins of uint16),
// chosen by tile_size_benchmark (docs/performance.md "Compact ray tables").
inline constexpr int kRaysTileCells = 64;
inline constexpr int kRaysMinTileCells = 4, kRaysMaxTileCells = 256;
// zstd's level: 3 (its default) compresses the campus at about 20:1 (docs/performance.md).
inline constexpr int kRaysZstdLevel = 3;
// HDF5's registered filter id of zstd (the HDF Group's list of third-party filters).
inline constexpr int kH5ZstdFilterId = 32015;
// A compact table's decompressed tiles held at most, unless the opener says otherwise.
inline constexpr std::size_t kDefaultTileCacheBytes = std::size_t{512} << 20;

// One compressed tile of a compact table, as the writer stores it (encode_tile).
struct EncodedTile {
  std::size_t index = 0;            // row-major among the table's tiles
  std::uint32_t crc32c = 0;         // of the decompressed tile
  std::vector<std::uint8_t> bytes;  // one zstd frame
};
// Encodes the tiles of the band of rows [band * tile_cells, ...) of `meta` (compact) from
// `rows`: the band's values as write_rows takes them (band rows x cols x angle_count), only the
// tiles holding a cast cell (cast_mask of the whole table). Deterministic: the same bytes
// whatever process or thread encodes them (the MPI build relies on it).
std::vector<EncodedTile> encode_tile_band(const RayTableMeta& meta,
                                          const std::vector<std::uint8_t>& cast_mask, int band,
                                          const void* rows);
// The same tiles for tile columns [tile_col0, tile_col1) of the band only, from `values`: the
// band's rows of those columns' cells (band rows x min(cols, tile_col1 * tile_cells) - tile_col0
// * tile_cells cells x angle_count), so a band can be cast and encoded in column blocks of
// bounded size whatever the width. Each tile's bytes are encode_tile_band's.
std::vector<EncodedTile> encode_tile_block(const RayTableMeta& meta,
                                           const std::vector<std::uint8_t>& cast_mask, int band,
                                           int tile_col0, int tile_col1, const void* values);

// Streams a table into a new file: rows are written in order, in slabs, then commit() renames
// the temporary file over the target. Destroying it without commit() removes the temporary.
// The layout is meta.layout's; a compact table takes slabs of whole tile bands (row0 and
// row_count multiples of tile_cells but for the last band) and holds no more than one band's
// compressed tiles, or takes tiles already encoded, by bands or column blocks of a band
// (write_encoded_band, write_encoded_tiles: each tile goes to the file as it comes).
class RayTableWriter {
 public:
  // cast_mask: one byte per cell (row-major, row 0 at the bottom), 1 = cast, 0 = not cast
  // (obstacle or unknown; its ranges are 0).
  RayTableWriter(std::filesystem::path target, RayTableMeta meta,
                 const std::vector<std::uint8_t>& cast_mask);
  ~RayTableWriter();
  RayTableWriter(const RayTableWriter&) = delete;
  RayTableWriter& operator=(const RayTableWriter&) = delete;

  const RayTableMeta& meta() const { return meta_; }
  // Writes rows [row0, row0 + row_count): row_count * cols * angle_count values of the
  // encoding's type (uint16_t or uint8_t), row-major, theta innermost. Rows must come in order.
  void write_rows(int row0, int row_count, const void* values);
  // Compact only: band `band`'s tiles as encode_tile_band made them, bands in order.
  void write_encoded_band(int band, const std::vector<EncodedTile>& tiles);
  // Compact only: tile columns [tile_col0, tile_col1) of band `band` as encode_tile_block made
  // them; blocks in order (a band's blocks left to right, then the next band). The file is the
  // same as from write_encoded_band of the whole band.
  void write_encoded_tiles(int band, int tile_col0, int tile_col1,
                           const std::vector<EncodedTile>& tiles);
  void commit();
  // Bytes of compressed tiles written so far (compact), or of the ranges (dense).
  std::uint64_t stored_bytes() const;

 private:
  struct Impl;
  RayTableMeta meta_;
  std::unique_ptr<Impl> impl_;
};

// What a consumer expects of a table; anything set is checked on open.
struct RayTableExpectation {
  std::optional<std::string> grid_sha256;
  std::optional<core::GridGeometry> geometry;
  std::optional<int> angle_count;
};

// A read-only table. Dense: a memory map. Opening reads and validates the metadata with HDF5 (every
// attribute against its limits and against metadata_crc32c, the cast mask against its count and
// checksum), finds the dataset's byte offset (H5Dget_offset), maps the bytes and keeps the file
// descriptor; view() reads them with plain loads, each block verified against its CRC-32C (and
// the file's size) on its first touch (mapping_fault.hpp). Compact: opening also reads the tile
// index (H5Dget_chunk_info_by_coord: each stored tile's byte offset and size, checked against the
// file), then view() reads through a TileCache of `tile_cache_bytes` (read with pread,
// decompressed and checked on first touch).
class RayTable {
 public:
  static RayTable open(const std::filesystem::path& path, const RayTableExpectation& expect = {},
                       std::size_t tile_cache_bytes = kDefaultTileCacheBytes);
  RayTable(RayTable&&) noexcept;
  RayTable& operator=(RayTable&&) noexcept;
  ~RayTable();

  const RayTableMeta& meta() const { return meta_; }
  const std::filesystem::path& path() const { return path_; }

  // The lookups (RayTableView): valid while this table lives (moves keep it valid).
  const RayTableView& view() const { return *view_; }
  const std::vector<std::uint8_t>& cast_mask() const { return cast_mask_; }

  // Verifies every block not verified yet (raycast-gen verify, verify-bundle); throws
  // core::Error at the first bad one, naming its cells.
  void verify_all() const;
  std::size_t block_count() const;
  std::size_t verified_block_count() const;
  // Compact: the tile cache (nullptr for a dense table).
  const TileCache* tiles() const { return tiles_.get(); }
  // Bytes the ranges take in the file: the compressed tiles, or the dense dataset.
  std::uint64_t stored_bytes() const;
  // Reads ahead the cells within radius_m of centre_m (metres, the table's frame) as a lookup
  // would: compact, decompresses their stored tiles into the cache (never more than its slots
  // less one, so a warm-up evicts nothing it loaded); dense, verifies their checksum blocks. So
  // the first filter update there finds them ready (ModuleTables::prepare: the tiles round the
  // entry door, off the control cycle). Not concurrently with lookups: before the table is
  // handed to the filter. Returns the tiles decompressed (compact) or blocks verified (dense).
  std::size_t warm(core::Vec2 centre_m, double radius_m) const;

 private:
  struct Guard;
  RayTable();
  std::filesystem::path path_;
  RayTableMeta meta_;
  std::vector<std::uint8_t> cast_mask_;
  std::unique_ptr<Guard> guard_;      // dense: the mapping, its descriptor, checksums and flags
  std::unique_ptr<TileCache> tiles_;  // compact
  std::optional<RayTableView> view_;  // over the mapping and cast_mask_
};

}  // namespace floorcast::artifacts
