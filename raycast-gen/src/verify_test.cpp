#include "floorcast/raycast/verify.hpp"

#include <gtest/gtest.h>

#include "floorcast/casters_testing/test_maps.hpp"
#include "floorcast/core/error.hpp"
#include "floorcast/raycast/cast_table.hpp"
#include "floorcast/testing/testing.hpp"

namespace floorcast::raycast {
namespace {

using floorcast::testing::TempDir;

TEST(Verify, PassesOnAGoodTable) {
  TempDir dir;
  const artifacts::OccupancyGrid grid = casters::testmaps::floor_plan(60, 50, 0.05, 2);
  CastOptions o;
  o.angle_count = 90;
  const artifacts::RayTable t = build_table(grid, o, dir / "rays.h5");
  VerifyOptions vo;
  vo.samples = 3000;
  const VerifyReport r = verify_table(t, grid, {}, vo);
  EXPECT_EQ(r.samples, 3000u);
  EXPECT_TRUE(r.passed()) << r.text();
  EXPECT_DOUBLE_EQ(r.allowed_m, 0.001);
  EXPECT_LE(r.p99, 0.0005 + 1e-6);
  EXPECT_NE(r.text().find("PASS"), std::string::npos);
}

// A table whose values are wrong (here: written by hand, every range 1 m) must core::fail.
TEST(Verify, CatchesWrongRangesAndMasks) {
  TempDir dir;
  const artifacts::OccupancyGrid grid = casters::testmaps::room(30, 30, 0.05);
  CastOptions o;
  o.angle_count = 8;
  const artifacts::RayTableMeta meta = table_meta(grid, o);
  const TableCaster rule(grid, o);
  {
    std::vector<std::uint8_t> mask = rule.cast_mask();
    mask[0] = 1;  // a wall cell marked as cast
    artifacts::RayTableWriter w(dir / "bad.h5", meta, mask);
    std::vector<std::uint16_t> v(meta.entry_count(), 1000);
    w.write_rows(0, meta.geometry.rows(), v.data());
    w.commit();
  }
  const artifacts::RayTable t = artifacts::RayTable::open(dir / "bad.h5");
  VerifyOptions vo;
  vo.samples = 500;
  const VerifyReport r = verify_table(t, grid, {}, vo);
  EXPECT_FALSE(r.passed());
  EXPECT_LT(r.fraction_within(), 0.5);
  EXPECT_EQ(r.mask_mismatches, 1u);
  EXPECT_GT(r.uncast_nonzero, 0u);
  EXPECT_NE(r.text().find("FAIL"), std::string::npos);
}

TEST(Verify, RefusesATableOfAnotherGrid) {
  TempDir dir;
  artifacts::OccupancyGrid grid = casters::testmaps::room(30, 30, 0.05);
  CastOptions o;
  o.angle_count = 8;
  const artifacts::RayTable t = build_table(grid, o, dir / "rays.h5");
  grid.set({10, 10}, artifacts::Cell::Occupied);
  EXPECT_THROW(verify_table(t, grid, {}, {}), core::StaleArtifactError);
}

}  // namespace
}  // namespace floorcast::raycast
