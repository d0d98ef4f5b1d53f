// The compact layout (format 3): lossless against the dense table of the same values, through
// a cache that holds every tile and through one of two slots that recycles them; readable by
// plain HDF5 (H5Dread through the zstd filter); and its hostile inputs refused.
#include <gtest/gtest.h>
#include <hdf5.h>
#include <zstd.h>

#include <filesystem>
#include <fstream>
#include <random>

#include "floorcast/artifacts/info.hpp"
#include "floorcast/artifacts/ray_table.hpp"
#include "floorcast/core/crc32c.hpp"
#include "floorcast/core/error.hpp"
#include "floorcast/testing/testing.hpp"
#include "forge.hpp"
#include "h5.hpp"

namespace floorcast::artifacts {
namespace {

// Runs f and expects a core::Error whose message holds `needle`.
template <class F>
void expect_error(F&& f, const std::string& needle) {
  try {
    f();
  } catch (const core::Error& e) {
    EXPECT_NE(std::string(e.what()).find(needle), std::string::npos) << e.what();
    return;
  }
  ADD_FAILURE() << "no error, expected one with '" << needle << "'";
}

// 70 x 45 cells in tiles of 16: 5 x 3 tiles, the last row and column of tiles cut by the grid.
RayTableMeta meta(RayTableLayout layout, RangeEncoding enc = RangeEncoding::U16) {
  RayTableMeta m;
  m.geometry = core::GridGeometry(70, 45, 0.05, {-1.0, 2.0});
  m.angles = core::AngleBins(24);
  m.max_range_m = 12.0;
  m.encoding = enc;
  m.range_scale_m = enc == RangeEncoding::U16 ? 0.001 : 0.05;
  m.grid_sha256 = std::string(64, 'd');
  m.generator = "test";
  m.layout = layout;
  m.tile_cells = layout == RayTableLayout::Compact ? 16 : 0;
  return m;
}

// Free cells: everything but a block of tiles (rows 16 .. 47, cols 0 .. 31: tiles (1, 0),
// (1, 1), (2, 0), (2, 1) not stored) and a scatter of single obstacles.
std::vector<std::uint8_t> mask_of(const RayTableMeta& m) {
  std::vector<std::uint8_t> mask(m.geometry.cell_count(), 1);
  for (int r = 0; r < m.geometry.rows(); ++r)
    for (int c = 0; c < m.geometry.cols(); ++c)
      if ((r >= 16 && r < 48 && c < 32) || (r * 7 + c * 3) % 11 == 0)
        mask[std::size_t(r) * std::size_t(m.geometry.cols()) + std::size_t(c)] = 0;
  return mask;
}

// Smooth ranges with noise, 0 where not cast: like a table, compressible but not trivially.
template <class T>
std::vector<T> values_of(const RayTableMeta& m, const std::vector<std::uint8_t>& mask) {
  std::mt19937 rng(7);
  const std::uint32_t top = m.encoding == RangeEncoding::U16 ? 12000 : 240;
  std::vector<T> v(m.entry_count());
  const int A = m.angles.count();
  for (std::size_t cell = 0; cell < m.geometry.cell_count(); ++cell)
    for (int k = 0; k < A; ++k)
      v[cell * std::size_t(A) + std::size_t(k)] =
          mask[cell] ? T((cell * 13 + std::size_t(k) * 97 + rng() % 5) % top) : T(0);
  return v;
}

template <class T>
void write(const std::filesystem::path& p, const RayTableMeta& m,
           const std::vector<std::uint8_t>& mask, const std::vector<T>& v, int slab) {
  RayTableWriter w(p, m, mask);
  const std::size_t row = std::size_t(m.geometry.cols()) * std::size_t(m.angles.count());
  for (int r0 = 0; r0 < m.geometry.rows(); r0 += slab)
    w.write_rows(r0, std::min(slab, m.geometry.rows() - r0), v.data() + std::size_t(r0) * row);
  w.commit();
}

class CompactTable : public ::testing::Test {
 protected:
  void SetUp() override {
    mask = mask_of(meta(RayTableLayout::Dense));
    values = values_of<std::uint16_t>(meta(RayTableLayout::Dense), mask);
    write(dense, meta(RayTableLayout::Dense), mask, values, 7);
    write(compact, meta(RayTableLayout::Compact), mask, values, 32);
  }
  testing::TempDir dir;
  std::filesystem::path dense = dir / "dense.h5", compact = dir / "compact.h5";
  std::vector<std::uint8_t> mask;
  std::vector<std::uint16_t> values;
};

std::size_t small_tile_bytes() { return 16 * 16 * 24 * 2; }

void expect_same_ranges(const RayTable& a, const RayTable& b, std::mt19937* shuffle) {
  const std::size_t cells = a.meta().geometry.cell_count();
  std::vector<std::size_t> order(cells);
  for (std::size_t i = 0; i < cells; ++i) order[i] = i;
  if (shuffle) std::shuffle(order.begin(), order.end(), *shuffle);
  const int A = a.meta().angles.count();
  for (std::size_t cell : order) {
    ASSERT_EQ(a.view().was_cast(cell), b.view().was_cast(cell)) << cell;
    const std::uint16_t* ra = a.view().cell_run<std::uint16_t>(cell);
    const std::uint16_t* rb = b.view().cell_run<std::uint16_t>(cell);
    for (int k = 0; k < A; ++k) {
      ASSERT_EQ(ra[k], rb[k]) << "cell " << cell << " bin " << k;
      ASSERT_EQ(a.view().raw(cell, k), b.view().raw(cell, k));
    }
  }
}

TEST_F(CompactTable, EveryRangeIsTheDenseTablesThroughAWholeCache) {
  const RayTable d = RayTable::open(dense), c = RayTable::open(compact);
  EXPECT_EQ(c.meta().layout, RayTableLayout::Compact);
  EXPECT_EQ(c.meta().tile_cells, 16);
  ASSERT_NE(c.tiles(), nullptr);
  EXPECT_EQ(c.tiles()->tile_count(), 15u);
  EXPECT_EQ(c.tiles()->stored_tiles(), 11u);
  EXPECT_TRUE(c.tiles()->holds_all());
  EXPECT_EQ(c.cast_mask(), d.cast_mask());
  EXPECT_LT(c.stored_bytes(), d.stored_bytes());
  EXPECT_TRUE(c.view().is_u16());
  EXPECT_TRUE(c.view().is_compact());
  expect_same_ranges(d, c, nullptr);
  EXPECT_EQ(c.tiles()->loads(), 11u);  // each stored tile decompressed once
  expect_same_ranges(d, c, nullptr);
  EXPECT_EQ(c.tiles()->loads(), 11u);
  // The RangeSource path: the nearest bin of a point's cell.
  const core::Vec2 p = c.meta().geometry.cell_center({3, 40});
  EXPECT_EQ(c.view().range_m(p, 0.3), d.view().range_m(p, 0.3));
}

TEST_F(CompactTable, EveryRangeIsTheDenseTablesThroughTwoRecycledSlots) {
  const RayTable d = RayTable::open(dense);
  const RayTable c = RayTable::open(compact, {}, 1);  // budget below one tile: 2 slots
  ASSERT_EQ(c.tiles()->slot_count(), 2u);
  EXPECT_FALSE(c.tiles()->holds_all());
  std::mt19937 rng(3);
  expect_same_ranges(d, c, &rng);
  EXPECT_GT(c.tiles()->loads(), 100u);
  // The run of the previous lookup survives the next one's load (the last slot filled is never
  // the next victim).
  const std::uint16_t* first = c.view().cell_run<std::uint16_t>(0);
  const std::uint16_t want = first[5];
  const std::uint16_t* other = c.view().cell_run<std::uint16_t>(69 * 45 + 44);
  EXPECT_EQ(first[5], want);
  EXPECT_EQ(other[0], values[(69 * 45 + 44) * 24]);
}

TEST_F(CompactTable, UInt8RoundTripsAndMovesKeepTheView) {
  const RayTableMeta m = meta(RayTableLayout::Compact, RangeEncoding::U8);
  const auto v = values_of<std::uint8_t>(m, mask);
  write(dir / "u8.h5", m, mask, v, 16);
  RayTable moved = RayTable::open(dir / "u8.h5");
  RayTable t = std::move(moved);
  EXPECT_FALSE(t.view().is_u16());
  for (std::size_t cell = 0; cell < m.geometry.cell_count(); ++cell)
    for (int k = 0; k < 24; ++k)
      ASSERT_EQ(t.view().u8_cell(cell)[k], v[cell * 24 + std::size_t(k)]);
  EXPECT_EQ(t.view().u16_cell(0), nullptr);
}

TEST_F(CompactTable, PlainHdf5ReadsTheSameValuesThroughTheZstdFilter) {
  h5::register_zstd_filter();
  const hid_t f = H5Fopen(compact.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT);
  ASSERT_GE(f, 0);
  const hid_t ds = H5Dopen2(f, "/ranges", H5P_DEFAULT);
  std::vector<std::uint16_t> got(values.size(), 1);
  ASSERT_GE(H5Dread(ds, H5T_NATIVE_UINT16, H5S_ALL, H5S_ALL, H5P_DEFAULT, got.data()), 0);
  H5Dclose(ds);
  H5Fclose(f);
  EXPECT_EQ(got, values);
}

TEST_F(CompactTable, EncodingIsDeterministicAndWriterChecksBands) {
  const RayTableMeta m = meta(RayTableLayout::Compact);
  const std::size_t row = 45 * 24;
  const auto a = encode_tile_band(m, mask, 2, values.data() + 32 * row);
  const auto b = encode_tile_band(m, mask, 2, values.data() + 32 * row);
  ASSERT_EQ(a.size(), 1u);  // tiles (2, 0) and (2, 1) hold no cast cell
  EXPECT_EQ(a[0].index, 2u * 3u + 2u);
  EXPECT_EQ(a[0].bytes, b[0].bytes);
  RayTableWriter w(dir / "w.h5", m, mask);
  EXPECT_THROW(w.write_rows(0, 7, values.data()), core::Error);  // not a whole band
  EXPECT_THROW(w.write_encoded_band(1, {}), core::Error);        // out of order
  w.write_rows(0, 16, values.data());
  EXPECT_THROW(w.write_encoded_band(1, {}), core::Error);  // band 1 has tile (1, 2) to store
  EXPECT_THROW(w.commit(), core::Error);                   // rows missing
}

// A band written in column blocks (encode_tile_block, write_encoded_tiles: how raycast-gen
// bounds its memory on wide maps) makes the file whole bands make, byte for byte.
TEST_F(CompactTable, ColumnBlocksWriteTheSameFile) {
  const RayTableMeta m = meta(RayTableLayout::Compact);
  const int T = 16, cols = 45, A = 24;
  const auto blocks = dir / "blocks.h5";
  {
    RayTableWriter w(blocks, m, mask);
    for (int b = 0; b < m.tile_rows(); ++b) {
      const int band_rows = std::min(T, m.geometry.rows() - b * T);
      // Blocks of one and two tile columns: [0, 1), [1, 3).
      for (auto [tc0, tc1] : {std::pair{0, 1}, std::pair{1, 3}}) {
        const int c0 = tc0 * T, w_cols = std::min(cols, tc1 * T) - c0;
        std::vector<std::uint16_t> block(std::size_t(band_rows) * std::size_t(w_cols) * A);
        for (int r = 0; r < band_rows; ++r)
          std::copy_n(values.data() + (std::size_t(b * T + r) * cols + std::size_t(c0)) * A,
                      std::size_t(w_cols) * A, block.data() + std::size_t(r) * w_cols * A);
        const auto tiles = encode_tile_block(m, mask, b, tc0, tc1, block.data());
        if (b == 0 && tc0 == 1) {
          EXPECT_THROW(w.write_encoded_tiles(0, 2, 3, tiles), core::Error);  // skips tile 1
          EXPECT_THROW(w.write_encoded_tiles(1, 0, 1, tiles), core::Error);  // band 0 unfinished
          EXPECT_THROW(w.commit(), core::Error);
        }
        w.write_encoded_tiles(b, tc0, tc1, tiles);
      }
    }
    w.commit();
  }
  EXPECT_EQ(testing::read_text(blocks), testing::read_text(compact));
}

// The read-ahead of a module switch (ModuleTables::prepare): the tiles round a point are
// decompressed before any lookup, once, never more than the cache's slots less one.
TEST_F(CompactTable, WarmDecompressesTheTilesRoundAPointOnce) {
  const RayTable t = RayTable::open(compact);
  // Cell (56, 38), inside tile (3, 2): a 10 cm disc stays within it.
  const core::Vec2 p = t.meta().geometry.cell_center({56, 38});
  EXPECT_EQ(t.warm(p, 0.1), 1u);
  EXPECT_EQ(t.tiles()->loads(), 1u);
  EXPECT_EQ(t.warm(p, 0.1), 0u);  // already there
  // 1 m round it: tile rows 2 .. 4, tile columns 1 .. 2 (20 cells each way), less tiles (2, 1)
  // (no cast cell: not stored) and (3, 2) (loaded).
  EXPECT_EQ(t.warm(p, 1.0), 4u);
  EXPECT_EQ(t.view().raw(t.meta().geometry.linear({56, 38}), 3),
            values[t.meta().geometry.linear({56, 38}) * 24 + 3]);
  EXPECT_EQ(t.warm({100.0, 100.0}, 1.0), 0u);  // off the map: nothing
  EXPECT_THROW(t.warm(p, -1.0), core::Error);
  EXPECT_THROW(t.warm({std::nan(""), 0.0}, 1.0), core::Error);
  // Two slots: one tile at most, the other slot kept for the lookup that follows.
  const RayTable small = RayTable::open(compact, {}, 2 * small_tile_bytes());
  ASSERT_EQ(small.tiles()->slot_count(), 2u);
  EXPECT_EQ(small.warm(p, 10.0), 1u);
}

TEST_F(CompactTable, InfoNamesTheLayoutTileAndSizes) {
  const std::string d = describe_artifact(compact);
  EXPECT_NE(d.find("compact"), std::string::npos) << d;
  EXPECT_NE(d.find("tiles 16 x 16"), std::string::npos) << d;
  EXPECT_NE(d.find("compressed"), std::string::npos) << d;
  EXPECT_NE(describe_artifact(dense).find("dense"), std::string::npos);
}

// ------------------------------------------------------------------ hostile files

// The byte offset of stored tile `i` in the file (through the reader's own index).
TileExtent extent(const std::filesystem::path& p, std::size_t i) {
  const RayTable t = RayTable::open(p);
  return t.tiles()->extents()[i];
}

void poke(const std::filesystem::path& p, std::uint64_t at, char byte) {
  std::fstream f(p, std::ios::in | std::ios::out | std::ios::binary);
  f.seekp(std::streamoff(at));
  f.write(&byte, 1);
}

TEST_F(CompactTable, AFlippedByteInATileFailsOnItsFirstTouch) {
  const TileExtent e = extent(compact, 0);
  ASSERT_GT(e.bytes, 100u);
  poke(compact, e.offset + e.bytes / 2, 0x55);
  const RayTable t = RayTable::open(compact);                       // the index is fine
  EXPECT_NO_THROW(t.view().cell_run<std::uint16_t>(16 * 45 + 40));  // another tile
  expect_error([&] { t.view().cell_run<std::uint16_t>(0); }, "tile 0");
  EXPECT_THROW(t.verify_all(), core::Error);
}

TEST_F(CompactTable, ATileThatDecompressesToTheWrongSizeIsRefused) {
  // A valid zstd frame of half a tile, written in place of tile 0 with its checksum.
  const RayTableMeta m = meta(RayTableLayout::Compact);
  std::vector<std::uint8_t> half(m.tile_bytes() / 2, 7);
  {
    forge::Open f(compact);
    const hid_t ds = H5Dopen2(f.id(), "/ranges", H5P_DEFAULT);
    std::vector<std::uint8_t> frame(1 << 20);
    const hsize_t off[3] = {0, 0, 0};
    const std::size_t n = ZSTD_compress(frame.data(), frame.size(), half.data(), half.size(), 3);
    ASSERT_GE(H5Dwrite_chunk(ds, H5P_DEFAULT, 0, off, n, frame.data()), 0);
    H5Dclose(ds);
  }
  const RayTable t = RayTable::open(compact);
  expect_error([&] { t.view().cell_run<std::uint16_t>(1); },
               "expected " + std::to_string(m.tile_bytes()));
}

TEST_F(CompactTable, AChecksumThatDoesNotMatchIsCaught) {
  std::vector<std::uint32_t> crc(15);
  {
    const RayTable t = RayTable::open(compact);
    for (std::size_t i = 0; i < 15; ++i) crc[i] = t.tiles()->extents()[i].crc32c;
  }
  crc[14] ^= 1;
  forge::overwrite(compact, "/tile_crc32c", H5T_NATIVE_UINT32, crc);
  const RayTable t = RayTable::open(compact);
  expect_error([&] { t.view().cell_run<std::uint16_t>(69 * 45 + 44); }, "CRC-32C");
  crc[14] ^= 1;
  crc[4] = 9;  // tile (1, 1): no cast cell, so no checksum
  forge::overwrite(compact, "/tile_crc32c", H5T_NATIVE_UINT32, crc);
  expect_error([&] { RayTable::open(compact); }, "holds no cast cell");
}

TEST_F(CompactTable, AnIndexPointingOutsideTheFileIsRefusedAtOpen) {
  const auto size = std::filesystem::file_size(compact);
  const TileExtent last = [&] {
    const RayTable t = RayTable::open(compact);
    TileExtent best;
    for (const TileExtent& e : t.tiles()->extents())
      if (e.offset > best.offset) best = e;
    return best;
  }();
  // The metadata HDF5 needs lies before the last tile when the file is cut inside it.
  std::filesystem::resize_file(compact, last.offset + last.bytes / 2);
  ASSERT_LT(std::filesystem::file_size(compact), size);
  EXPECT_THROW(RayTable::open(compact), core::Error);
}

TEST_F(CompactTable, AMaskThatNamesAMissingTileIsRefused) {
  // Cast one cell of tile (1, 0), which is not stored: checksums recomputed by the forger.
  std::vector<std::uint8_t> m = mask;
  m[16 * 45 + 0] = 1;
  forge::overwrite(compact, "/cast_mask", H5T_NATIVE_UINT8, m);
  forge::set_int(compact, "cast_mask_crc32c", core::crc32c(m.data(), m.size()));
  std::size_t cast = 0;
  for (auto c : m) cast += c;
  forge::set_int(compact, "cast_cells", std::int64_t(cast));
  RayTableMeta md = meta(RayTableLayout::Compact);
  forge::set_int(compact, "metadata_crc32c", core::crc32c(md.canonical_text(cast, 256)));
  expect_error([&] { RayTable::open(compact); }, "is not stored");
}

TEST_F(CompactTable, ALyingTileSizeIsCaughtByTheMetadataChecksum) {
  forge::set_int(compact, "tile_cells", 32);
  EXPECT_THROW(RayTable::open(compact), core::Error);
  forge::set_int(compact, "tile_cells", 12);
  expect_error([&] { RayTable::open(compact); }, "power of two");
}

}  // namespace
}  // namespace floorcast::artifacts
