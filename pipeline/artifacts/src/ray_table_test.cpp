#include "floorcast/artifacts/ray_table.hpp"

#include <gtest/gtest.h>

#include <filesystem>

#include "floorcast/artifacts/info.hpp"
#include "floorcast/core/error.hpp"
#include "floorcast/testing/testing.hpp"

namespace floorcast::artifacts {
namespace {

RayTableMeta sample_meta(RangeEncoding enc = RangeEncoding::U16) {
  RayTableMeta m;
  m.geometry = core::GridGeometry(5, 7, 0.05, {0.5, 0.25});
  m.angles = core::AngleBins(36);
  m.max_range_m = 10.0;
  m.encoding = enc;
  m.range_scale_m = enc == RangeEncoding::U16 ? 0.001 : 0.05;
  m.grid_sha256 = std::string(64, 'c');
  m.generator = "test";
  return m;
}

// Value of entry (cell, k) in the test pattern.
std::uint16_t pattern(std::size_t cell, int k, std::uint16_t mod) {
  return std::uint16_t((cell * 37 + std::size_t(k) * 11) % mod);
}

template <class T>
void write_table(const std::filesystem::path& p, const RayTableMeta& m, std::uint16_t mod,
                 int rows_per_slab) {
  std::vector<std::uint8_t> mask(m.geometry.cell_count(), 1);
  mask[3] = 0;
  RayTableWriter w(p, m, mask);
  const int A = m.angles.count(), C = m.geometry.cols();
  for (int r0 = 0; r0 < m.geometry.rows(); r0 += rows_per_slab) {
    const int n = std::min(rows_per_slab, m.geometry.rows() - r0);
    std::vector<T> slab(std::size_t(n) * std::size_t(C) * std::size_t(A));
    for (int r = 0; r < n; ++r)
      for (int c = 0; c < C; ++c)
        for (int k = 0; k < A; ++k) {
          const std::size_t cell = std::size_t(r0 + r) * std::size_t(C) + std::size_t(c);
          slab[(std::size_t(r) * std::size_t(C) + std::size_t(c)) * std::size_t(A) +
               std::size_t(k)] = T(pattern(cell, k, mod));
        }
    w.write_rows(r0, n, slab.data());
  }
  w.commit();
}

TEST(RayTable, MmapReaderSeesWhatTheWriterWrote) {
  testing::TempDir dir;
  const auto p = dir / "rays.h5";
  const RayTableMeta m = sample_meta();
  write_table<std::uint16_t>(p, m, 10000, 2);
  const RayTable t = RayTable::open(p);
  EXPECT_EQ(t.meta().geometry, m.geometry);
  EXPECT_EQ(t.meta().angles.count(), 36);
  EXPECT_FALSE(t.view().was_cast(3));
  EXPECT_TRUE(t.view().was_cast(4));
  for (std::size_t cell = 0; cell < m.geometry.cell_count(); ++cell)
    for (int k = 0; k < 36; ++k) {
      ASSERT_EQ(t.view().raw(cell, k), pattern(cell, k, 10000));
      ASSERT_FLOAT_EQ(t.view().range_m(cell, k), float(pattern(cell, k, 10000)) * 0.001f);
    }
  EXPECT_EQ(t.view().u16_cell(1)[0], pattern(1, 0, 10000));
  EXPECT_EQ(testing::count_files(dir.path()), 1);
  EXPECT_NE(describe_artifact(p).find("uint16"), std::string::npos);
}

TEST(RayTable, CompactEncodingRoundTrips) {
  testing::TempDir dir;
  const auto p = dir / "rays8.h5";
  const RayTableMeta m = sample_meta(RangeEncoding::U8);
  write_table<std::uint8_t>(p, m, 200, 5);
  const RayTable t = RayTable::open(p);
  EXPECT_EQ(t.meta().encoding, RangeEncoding::U8);
  for (std::size_t cell = 0; cell < m.geometry.cell_count(); ++cell)
    for (int k = 0; k < 36; ++k) ASSERT_EQ(t.view().raw(cell, k), pattern(cell, k, 200));
  EXPECT_FLOAT_EQ(t.view().range_m(std::size_t(0), 1), float(pattern(0, 1, 200)) * 0.05f);
}

TEST(RayTable, DatasetIsPageAligned) {
  // The whole point of the layout: mapping from an aligned offset. Check via the reader's
  // pointer, which mmap gives page-aligned plus the dataset's skew within its page. HDF5 aligns
  // objects of at least kRaysAlignment bytes, so use a table larger than that.
  testing::TempDir dir;
  const auto p = dir / "rays.h5";
  RayTableMeta m = sample_meta();
  m.angles = core::AngleBins(360);  // 5 x 7 x 360 x 2 bytes
  write_table<std::uint16_t>(p, m, 1000, 5);
  const RayTable t = RayTable::open(p);
  EXPECT_EQ(reinterpret_cast<std::uintptr_t>(t.view().u16_cell(0)) % kRaysAlignment, 0u);
}

TEST(RayTable, RefusesStaleOrForeignTables) {
  testing::TempDir dir;
  const auto p = dir / "rays.h5";
  write_table<std::uint16_t>(p, sample_meta(), 1000, 5);
  EXPECT_THROW(RayTable::open(p, {std::string(64, 'd'), {}, {}}), core::StaleArtifactError);
  EXPECT_THROW(RayTable::open(p, {{}, core::GridGeometry(5, 7, 0.1, {0.5, 0.25}), {}}),
               core::StaleArtifactError);
  EXPECT_THROW(RayTable::open(p, {{}, {}, 360}), core::StaleArtifactError);
  try {
    RayTable::open(p, {std::string(64, 'd'), {}, {}});
  } catch (const core::Error& e) {
    EXPECT_NE(std::string(e.what()).find("rebuild it with raycast-gen"), std::string::npos);
  }
  EXPECT_NO_THROW(RayTable::open(p, {std::string(64, 'c'), sample_meta().geometry, 36}));
}

TEST(RayTable, TruncatedTableIsRefused) {
  testing::TempDir dir;
  const auto p = dir / "rays.h5";
  write_table<std::uint16_t>(p, sample_meta(), 1000, 5);
  std::filesystem::resize_file(p, std::filesystem::file_size(p) - 100);
  EXPECT_THROW(RayTable::open(p), core::Error);
}

TEST(RayTable, WriterValidatesAndCleansUp) {
  testing::TempDir dir;
  const auto p = dir / "rays.h5";
  RayTableMeta m = sample_meta();
  m.max_range_m = std::nan("");
  EXPECT_THROW(RayTableWriter(p, m, std::vector<std::uint8_t>(35, 1)), core::Error);
  m = sample_meta();
  m.max_range_m = 70.0;  // more than 65.535 m at 1 mm
  EXPECT_THROW(RayTableWriter(p, m, std::vector<std::uint8_t>(35, 1)), core::Error);
  m = sample_meta();
  EXPECT_THROW(RayTableWriter(p, m, std::vector<std::uint8_t>(34, 1)), core::Error);
  {
    RayTableWriter w(p, m, std::vector<std::uint8_t>(35, 1));
    std::vector<std::uint16_t> row(7 * 36);
    EXPECT_THROW(w.write_rows(1, 1, row.data()), core::Error);  // out of order
    w.write_rows(0, 1, row.data());
    EXPECT_THROW(w.commit(), core::Error);  // incomplete
  }                                         // abandoned: the temporary goes away, nothing is left
  EXPECT_EQ(testing::count_files(dir.path()), 0);
  EXPECT_THROW(RayTableWriter(dir / "no/dir/rays.h5", m, std::vector<std::uint8_t>(35, 1)),
               core::Error);
}

}  // namespace
}  // namespace floorcast::artifacts
