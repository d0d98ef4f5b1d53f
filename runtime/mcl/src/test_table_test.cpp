#include "floorcast/mcl_testing/test_table.hpp"

#include <gtest/gtest.h>

#include "floorcast/mcl/rng.hpp"

namespace floorcast::mcl::testing {
namespace {

// The exact traversal caster agrees with the brute-force oracle (ray vs every square) to 1e-9 m
// on random small grids, from random points in free cells.
TEST(TestCaster, TraversalMatchesBruteForce) {
  Rng rng(21);
  for (int trial = 0; trial < 20; ++trial) {
    SyntheticGrid g(12, 15, 0.25, {rng.uniform(-2, 2), rng.uniform(-2, 2)});
    for (auto& o : g.occupied) o = rng.uniform() < 0.15 ? 1 : 0;
    for (int k = 0; k < 200; ++k) {
      const std::size_t cell = rng.below(g.geometry.cell_count());
      if (g.occupied[cell]) continue;
      const Vec2 ll = g.geometry.cell_lower_left(g.geometry.cell_at(cell));
      const Vec2 p{ll.x + 0.25 * rng.uniform(), ll.y + 0.25 * rng.uniform()};
      const double th = rng.uniform(-4, 4);
      ASSERT_NEAR(cast_exact(g, p, th, 100.0), cast_brute(g, p, th, 100.0), 1e-9)
          << "trial " << trial << " theta " << th;
    }
  }
}

}  // namespace
}  // namespace floorcast::mcl::testing
