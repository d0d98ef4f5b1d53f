// Hostile and damaged artifacts (issue 16): every class of refusal of the grid.h5, rays.h5 and
// navmesh.h5 readers, on files written by the writers and then edited the way a bit flip, a
// forger or an unlucky `cp` would.
#include <gtest/gtest.h>
#include <unistd.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <string>

#include "floorcast/artifacts/info.hpp"
#include "floorcast/artifacts/mapping_fault.hpp"
#include "floorcast/artifacts/navmesh.hpp"
#include "floorcast/artifacts/occupancy_grid.hpp"
#include "floorcast/artifacts/ray_table.hpp"
#include "floorcast/core/crc32c.hpp"
#include "floorcast/core/error.hpp"
#include "floorcast/testing/testing.hpp"
#include "forge.hpp"

namespace floorcast::artifacts {
namespace {

namespace fs = std::filesystem;
using testing::TempDir;

// Runs f and returns the message of the core::Error it throws ("" if none).
template <class F>
std::string error_of(F&& f) {
  try {
    f();
  } catch (const core::Error& e) {
    return e.what();
  }
  return "";
}

#define EXPECT_REFUSED(expr, needle)                                                \
  do {                                                                              \
    const std::string msg_ = error_of([&] { (void)(expr); });                       \
    EXPECT_NE(msg_.find(needle), std::string::npos) << "message: '" << msg_ << "'"; \
  } while (0)

OccupancyGrid sample_grid() {
  OccupancyGrid g(core::GridGeometry(30, 40, 0.05, {1.0, -2.0}), Cell::Free);
  g.set({0, 0}, Cell::Occupied);
  return g;
}

RayTableMeta sample_meta() {
  RayTableMeta m;
  m.geometry = core::GridGeometry(30, 40, 0.05, {1.0, -2.0});  // 1200 cells: 2 blocks
  m.angles = core::AngleBins(36);
  m.max_range_m = 12.0;
  m.grid_sha256 = sample_grid().content_sha256();
  m.generator = "test";
  m.module = 3;
  return m;
}

// Ranges of 1 m .. 1.2 m; cell 5 not cast.
void write_table(const fs::path& p, const RayTableMeta& m = sample_meta()) {
  std::vector<std::uint8_t> mask(m.geometry.cell_count(), 1);
  mask[5] = 0;
  RayTableWriter w(p, m, mask);
  std::vector<std::uint16_t> v(m.entry_count());
  for (std::size_t i = 0; i < v.size(); ++i) v[i] = i / 36 == 5 ? 0 : std::uint16_t(1000 + i % 200);
  w.write_rows(0, m.geometry.rows(), v.data());
  w.commit();
}

std::vector<std::uint16_t> ranges_of(const fs::path& p) {
  return forge::read<std::uint16_t>(p, "/ranges", H5T_NATIVE_UINT16, sample_meta().entry_count());
}

// ---------------------------------------------------------------- rays.h5 attributes

class RaysFile : public ::testing::Test {
 protected:
  void SetUp() override { write_table(p); }
  TempDir dir;
  fs::path p = dir / "rays.h5";
};

TEST_F(RaysFile, AFlippedBitInTheOriginIsCaught) {
  // Bit 51 of 1.0 is the top mantissa bit: 1.0 becomes 1.5 (the table would move 0.5 m).
  forge::set_doubles(p, "origin_m", {1.5, -2.0});
  EXPECT_REFUSED(RayTable::open(p), "metadata_crc32c");
}

TEST_F(RaysFile, LyingScaleResolutionAngleAndRangeAreCaught) {
  forge::set_double(p, "range_scale_m", 0.002);
  EXPECT_REFUSED(RayTable::open(p), "metadata_crc32c");
  write_table(p);
  forge::set_double(p, "resolution_m", 0.06);
  EXPECT_REFUSED(RayTable::open(p), "metadata_crc32c");
  write_table(p);
  forge::set_double(p, "angle0_rad", 0.1);
  EXPECT_REFUSED(RayTable::open(p), "metadata_crc32c");
  write_table(p);
  forge::set_double(p, "max_range_m", 20.0);
  EXPECT_REFUSED(RayTable::open(p), "metadata_crc32c");
}

TEST_F(RaysFile, ImplausibleValuesAreRefusedByTheirLimits) {
  forge::set_double(p, "max_range_m", 1e-300);
  EXPECT_REFUSED(RayTable::open(p), "max_range_m");
  write_table(p);
  forge::set_double(p, "resolution_m", 1e-40);
  EXPECT_REFUSED(RayTable::open(p), "cell size");
  write_table(p);
  forge::set_double(p, "angle0_rad", 1e6);
  EXPECT_REFUSED(RayTable::open(p), "angle0_rad");
  write_table(p);
  forge::set_double(p, "range_scale_m", 1e-9);
  EXPECT_REFUSED(RayTable::open(p), "range_scale_m");
}

TEST_F(RaysFile, AModuleBeyondInt32IsNotTruncated) {
  forge::set_int(p, "module", (std::int64_t{1} << 32) + 3);
  EXPECT_REFUSED(RayTable::open(p), "module = 4294967299 is out of range");
}

TEST_F(RaysFile, CastMaskValuesAndCountAreChecked) {
  std::vector<std::uint8_t> mask(1200, 1);
  mask[5] = 2;
  forge::overwrite(p, "/cast_mask", H5T_NATIVE_UINT8, mask);
  EXPECT_REFUSED(RayTable::open(p), "expected 0 or 1");
  write_table(p);
  forge::set_int(p, "cast_cells", 1200);
  EXPECT_REFUSED(RayTable::open(p), "cast_cells says 1200");
  write_table(p);
  mask[5] = 1;
  mask[6] = 0;  // same count, other cell
  forge::overwrite(p, "/cast_mask", H5T_NATIVE_UINT8, mask);
  EXPECT_REFUSED(RayTable::open(p), "cast_mask_crc32c");
}

TEST_F(RaysFile, OlderFormatIsStaleAndSaysHowToRebuild) {
  forge::set_int(p, "format_version", 1);
  try {
    RayTable::open(p);
    FAIL() << "opened a version 1 table";
  } catch (const core::StaleArtifactError& e) {
    EXPECT_NE(std::string(e.what()).find("make floors"), std::string::npos) << e.what();
  }
}

// ---------------------------------------------------------------- rays.h5 block checksums

TEST_F(RaysFile, AFlippedBitInTheRangesFailsOnFirstTouchOfItsBlock) {
  auto v = ranges_of(p);
  v[1100 * 36 + 7] ^= 0x10;  // cell 1100: block 1
  forge::overwrite(p, "/ranges", H5T_NATIVE_UINT16, v);
  const RayTable t = RayTable::open(p);  // opening reads no range
  EXPECT_EQ(t.block_count(), 2u);
  EXPECT_EQ(t.verified_block_count(), 0u);
  EXPECT_NEAR(t.view().range_m(std::size_t(0), 3), 1.003, 1e-9);  // block 0 is fine
  EXPECT_EQ(t.verified_block_count(), 1u);
  EXPECT_REFUSED(t.view().range_m(std::size_t(1100), 0), "cells 1024 .. 1199");
  EXPECT_REFUSED(t.view().cell_run<std::uint16_t>(1150), "do not match their CRC-32C");
  EXPECT_REFUSED(t.verify_all(), "checksum block 1");
}

TEST_F(RaysFile, ARangeBeyondTheMaxRangeIsRefusedEvenWithAMatchingChecksum) {
  // A forger who recomputes the checksum: 65 m in a 12 m table.
  auto v = ranges_of(p);
  v[10 * 36] = 65000;
  forge::overwrite(p, "/ranges", H5T_NATIVE_UINT16, v);
  std::vector<std::uint32_t> crc = {core::crc32c(v.data(), 1024 * 36 * 2),
                                    core::crc32c(v.data() + 1024 * 36, 176 * 36 * 2)};
  forge::overwrite(p, "/range_crc32c", H5T_NATIVE_UINT32, crc);
  const RayTable t = RayTable::open(p);
  EXPECT_REFUSED(t.view().raw(10, 0), "stored range of 65000 units, beyond the max range's 12000");
  // The untouched block still reads.
  EXPECT_NO_THROW(t.view().raw(1100, 0));
}

TEST_F(RaysFile, VerifyAllChecksEveryBlockOnce) {
  const RayTable t = RayTable::open(p);
  t.verify_all();
  EXPECT_EQ(t.verified_block_count(), 2u);
  const RayTable moved = [&] {
    RayTable a = RayTable::open(p);
    RayTable b = std::move(a);
    return b;
  }();
  EXPECT_NEAR(moved.view().range_m(std::size_t(0), 1), 1.001, 1e-9);
}

TEST_F(RaysFile, MissingOrWrongChecksumTableIsRefused) {
  {
    forge::Open f(p);
    H5Ldelete(f.id(), "/range_crc32c", H5P_DEFAULT);
  }
  EXPECT_REFUSED(RayTable::open(p), "missing dataset /range_crc32c");
  write_table(p);
  forge::set_int(p, "checksum_block_cells", 1000);
  EXPECT_REFUSED(RayTable::open(p), "not a power of two");
}

// ---------------------------------------------------------------- mapping faults

TEST_F(RaysFile, TruncatedWhileMappedIsAClearErrorOnFirstTouch) {
  const RayTable t = RayTable::open(p);
  fs::resize_file(p, 4096);  // what `cp other.h5 rays.h5` does first
  EXPECT_REFUSED(t.view().raw(0, 0), "truncated or overwritten in place while mapped");
}

TEST_F(RaysFile, TruncatedUnderAVerifiedBlockStopsWithAClearMessage) {
  // The block was verified before the file shrank: the next read of it is SIGBUS, which the
  // handler turns into one line and exit status kMappingFaultExitCode (after the hook).
  EXPECT_EXIT(
      {
        const RayTable t = RayTable::open(p);
        (void)t.view().raw(1100, 0);
        static std::atomic<bool> stopped{false};
        set_mapping_fault_hook([] { stopped.store(true); });
        fs::resize_file(p, 0);
        volatile std::uint32_t sink = t.view().raw(1199, 35);
        (void)sink;
        std::_Exit(0);  // not reached
      },
      ::testing::ExitedWithCode(kMappingFaultExitCode),
      "rays.h5 was truncated or overwritten in place while in use .*Replace tables by rename");
}

// ---------------------------------------------------------------- links and foreign storage

class GridFileHostile : public ::testing::Test {
 protected:
  void SetUp() override {
    write_grid_file(p, sample_grid(), {"plan.png", "", "test", 3});
    write_grid_file(other, sample_grid(), {"plan.png", "", "test", 3});
  }
  TempDir dir;
  fs::path p = dir / "grid.h5", other = dir / "other.h5";
};

TEST_F(GridFileHostile, ExternalLinkIsRefused) {
  forge::link_external(p, "/occupancy", other, "/occupancy");
  EXPECT_REFUSED(read_grid_file(p), "/occupancy is an external link (to another file)");
  EXPECT_REFUSED(describe_artifact(p), "external link");
}

TEST_F(GridFileHostile, SoftLinkIsRefused) {
  std::vector<std::uint8_t> cells(1200, 0);
  {
    forge::Open f(p);
    const hsize_t dims[2] = {30, 40};
    const hid_t s = H5Screate_simple(2, dims, nullptr);
    const hid_t d = H5Dcreate2(f.id(), "/elsewhere", H5T_NATIVE_UINT8, s, H5P_DEFAULT, H5P_DEFAULT,
                               H5P_DEFAULT);
    H5Dclose(d);
    H5Sclose(s);
  }
  forge::link_soft(p, "/occupancy", "/elsewhere");
  EXPECT_REFUSED(read_grid_file(p), "/occupancy is a soft link");
}

TEST_F(GridFileHostile, ExternalStorageIsRefused) {
  const hid_t dcpl = H5Pcreate(H5P_DATASET_CREATE);
  H5Pset_external(dcpl, (dir / "raw.bin").c_str(), 0, 1200);
  std::vector<std::uint8_t> cells = sample_grid().cells();
  forge::replace_u8_2d(p, "/occupancy", 30, 40, dcpl, &cells);
  H5Pclose(dcpl);
  EXPECT_REFUSED(read_grid_file(p), "has external storage");
}

TEST_F(GridFileHostile, VirtualDatasetIsRefused) {
  const hid_t dcpl = H5Pcreate(H5P_DATASET_CREATE);
  const hsize_t dims[2] = {30, 40};
  const hid_t src_space = H5Screate_simple(2, dims, nullptr);
  H5Pset_virtual(dcpl, src_space, other.c_str(), "/occupancy", src_space);
  forge::replace_u8_2d(p, "/occupancy", 30, 40, dcpl, nullptr);
  H5Sclose(src_space);
  H5Pclose(dcpl);
  EXPECT_REFUSED(read_grid_file(p), "is a virtual dataset");
}

TEST_F(GridFileHostile, CompressedHugeDatasetIsRefusedBeforeReading) {
  // 65536 x 65536 zeros deflate to a few KiB: the reader must not size 4 GiB from it.
  forge::set_int(p, "rows", 65536);
  forge::set_int(p, "cols", 65536);
  {
    forge::Open f(p);
    H5Ldelete(f.id(), "/occupancy", H5P_DEFAULT);
    const hsize_t dims[2] = {65536, 65536}, chunk[2] = {4096, 4096};
    const hid_t s = H5Screate_simple(2, dims, nullptr);
    const hid_t dcpl = H5Pcreate(H5P_DATASET_CREATE);
    H5Pset_chunk(dcpl, 2, chunk);
    H5Pset_deflate(dcpl, 9);
    const hid_t d =
        H5Dcreate2(f.id(), "/occupancy", H5T_NATIVE_UINT8, s, H5P_DEFAULT, dcpl, H5P_DEFAULT);
    H5Dclose(d);
    H5Pclose(dcpl);
    H5Sclose(s);
  }
  EXPECT_LT(fs::file_size(p), 1u << 20);
  EXPECT_REFUSED(read_grid_file(p), "is compressed or filtered");
  EXPECT_REFUSED(describe_artifact(p), "is compressed or filtered");
}

TEST(RaysFileLinks, ExternalLinkedCastMaskIsRefused) {
  TempDir dir;
  write_table(dir / "rays.h5");
  write_table(dir / "other.h5");
  forge::link_external(dir / "rays.h5", "/cast_mask", dir / "other.h5", "/cast_mask");
  EXPECT_REFUSED(RayTable::open(dir / "rays.h5"), "/cast_mask is an external link");
}

// ---------------------------------------------------------------- navmesh.h5

NavMesh sample_mesh() {
  NavMesh m;
  m.module = 4;
  m.robot_radius_m = 0.2;
  m.free_space = {{{{0, 0}, {2, 0}, {2, 1}, {0, 1}}, {{{0.5, 0.4}, {0.5, 0.6}, {0.7, 0.6}}}}};
  m.eroded = {{{{0.2, 0.2}, {1.8, 0.2}, {1.8, 0.8}, {0.2, 0.8}}, {}}};
  m.vertices = {{0.2, 0.2}, {1.8, 0.2}, {1.8, 0.8}, {0.2, 0.8}};
  m.triangles = {{0, 1, 3}, {1, 2, 3}};
  m.adjacency = {{-1, 1, -1}, {-1, -1, 0}};
  m.portals = {{"d04-05", PortalKind::Door, 5, {2, 0.2}, {2, 0.8}}};
  return m;
}

class NavMeshHostile : public ::testing::Test {
 protected:
  void SetUp() override { write_navmesh_file(p, sample_mesh(), {"walls.csv", "", "test"}); }
  TempDir dir;
  fs::path p = dir / "navmesh.h5";
};

TEST_F(NavMeshHostile, RingOffsetsBeyondThePointsAreRefusedBeforeUse) {
  // 7 points: outer ring 0..4, hole 4..7. A middle offset past the end would read 93 points
  // out of bounds if the table were trusted.
  forge::overwrite(p, "/free_space/ring_offsets", H5T_NATIVE_INT64,
                   std::vector<std::int64_t>{0, 100, 7});
  EXPECT_REFUSED(read_navmesh_file(p), "/free_space/ring_offsets[1] = 100 is outside 0 .. 7");
}

TEST_F(NavMeshHostile, DecreasingOrMisplacedOffsetsAreRefused) {
  forge::overwrite(p, "/free_space/ring_offsets", H5T_NATIVE_INT64,
                   std::vector<std::int64_t>{0, 5, 4});
  EXPECT_REFUSED(read_navmesh_file(p), "ring_offsets[2] = 4 is outside 5 .. 7");
  forge::overwrite(p, "/free_space/ring_offsets", H5T_NATIVE_INT64,
                   std::vector<std::int64_t>{-3, 4, 7});
  EXPECT_REFUSED(read_navmesh_file(p), "ring_offsets[0] = -3, expected 0");
  forge::overwrite(p, "/free_space/ring_offsets", H5T_NATIVE_INT64,
                   std::vector<std::int64_t>{0, 3, 6});
  EXPECT_REFUSED(read_navmesh_file(p), "ends at 6, expected 7");
}

TEST_F(NavMeshHostile, PortalToANegativeModuleIsRefused) {
  forge::overwrite(p, "/portals/target_module", H5T_NATIVE_INT32, std::vector<std::int32_t>{-1});
  EXPECT_REFUSED(read_navmesh_file(p), "leads to module -1");
  EXPECT_REFUSED(describe_artifact(p), "leads to module -1");
}

TEST(NavMeshValidate, ZeroTrianglesOrAPortalToItselfAreNotAMesh) {
  NavMesh m = sample_mesh();
  m.triangles.clear();
  m.adjacency.clear();
  EXPECT_REFUSED(m.validate(), "has no triangles");
  TempDir dir;
  EXPECT_THROW(write_navmesh_file(dir / "n.h5", m, {}), core::Error);
  EXPECT_EQ(testing::count_files(dir.path()), 0);
  m = sample_mesh();
  m.portals[0].target_module = 4;
  EXPECT_REFUSED(m.validate(), "leads to its own module 4");
}

}  // namespace
}  // namespace floorcast::artifacts
