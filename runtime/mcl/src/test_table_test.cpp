#include "floorcast/mcl_testing/test_table.hpp"

#include <gtest/gtest.h>

#include <cmath>

#include "floorcast/mcl/rng.hpp"

namespace floorcast::mcl::testing {
namespace {

// The in-memory table holds, for every free cell and bin, the reference caster's range from the
// cell's centre (the obviously-correct oracle of floorcast::casters), rounded to the scale.
TEST(InMemoryTable, HoldsTheReferenceRangesFromCellCentres) {
  Rng rng(21);
  for (int trial = 0; trial < 5; ++trial) {
    SyntheticGrid g(12, 15, 0.25, {rng.uniform(-2, 2), rng.uniform(-2, 2)});
    for (auto& o : g.occupied) o = rng.uniform() < 0.15 ? 1 : 0;
    const InMemoryTable t(g, 72, 5.0, 0.001);
    const artifacts::OccupancyGrid grid = g.occupancy();
    const casters::ReferenceGridCaster ref(grid, casters::Border::Wall, 5.0);
    for (std::size_t cell = 0; cell < g.geometry.cell_count(); ++cell) {
      ASSERT_EQ(t.view.was_cast(cell), g.occupied[cell] == 0) << cell;
      const core::Vec2 c = g.geometry.cell_center(g.geometry.cell_at(cell));
      for (int k = 0; k < 72; ++k) {
        if (!t.view.was_cast(cell)) {
          ASSERT_EQ(t.view.raw(cell, k), 0u);
          continue;
        }
        ASSERT_NEAR(t.view.range_m(cell, k), ref.range_m(c, t.view.angles().angle(k)),
                    0.0005 + 1e-9)
            << "trial " << trial << " cell " << cell << " bin " << k;
      }
    }
  }
}

TEST(InMemoryTable, U8StoresCellUnits) {
  SyntheticGrid g(10, 10, 0.1);
  g.border();
  const InMemoryTable t(g, 4, 2.0, 0.05, /*as_u8=*/true);
  ASSERT_FALSE(t.view.is_u16());
  const std::size_t cell = g.geometry.linear({5, 2});  // centre (0.25, 0.55)
  EXPECT_EQ(t.view.raw(cell, 2), 3u);                  // 180 degrees: wall at x = 0.1, 0.15 m
  EXPECT_EQ(t.view.raw(cell, 0), 13u);                 // 0 degrees: wall at x = 0.9, 0.65 m
  EXPECT_NEAR(t.view.range_m(cell, 0), 0.65, 1e-12);
}

}  // namespace
}  // namespace floorcast::mcl::testing
