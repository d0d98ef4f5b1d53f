#include "floorcast/mcl/likelihood_field.hpp"

#include <gtest/gtest.h>

#include <cmath>

#include "floorcast/mcl/rng.hpp"
#include "floorcast/mcl_testing/test_table.hpp"

namespace floorcast::mcl {
namespace {

TEST(LikelihoodField, DistanceTransformMatchesBruteForce) {
  Rng rng(4);
  for (int trial = 0; trial < 10; ++trial) {
    const int rows = 5 + int(rng.below(30)), cols = 5 + int(rng.below(30));
    std::vector<std::uint8_t> obs(std::size_t(rows * cols));
    for (auto& o : obs) o = rng.uniform() < 0.05 ? 1 : 0;
    const auto d = distance_transform(rows, cols, obs);
    for (int r = 0; r < rows; ++r)
      for (int c = 0; c < cols; ++c) {
        double best = std::numeric_limits<double>::infinity();
        for (int r2 = 0; r2 < rows; ++r2)
          for (int c2 = 0; c2 < cols; ++c2)
            if (obs[std::size_t(r2 * cols + c2)]) best = std::min(best, std::hypot(r - r2, c - c2));
        const float got = d[std::size_t(r * cols + c)];
        if (std::isinf(best)) {
          EXPECT_EQ(got, std::numeric_limits<float>::max());
        } else {
          ASSERT_NEAR(got, best, 1e-4) << r << "," << c;
        }
      }
  }
}

TEST(LikelihoodField, ObstaclesAreWhereTheRaysEnd) {
  testing::SyntheticGrid g(20, 30, 0.1);
  g.border();
  g.box(8, 10, 11, 14);
  const testing::InMemoryTable t(g, 360, 12.0);
  const auto obs = obstacles_from_table(t.view);
  // Every occupied cell that touches a free cell (4-neighbourhood) is found, nothing else.
  for (int r = 0; r < 20; ++r)
    for (int c = 0; c < 30; ++c) {
      bool touches = false;
      for (auto [dr, dc] : {std::pair{1, 0}, {-1, 0}, {0, 1}, {0, -1}})
        touches |=
            r + dr >= 0 && r + dr < 20 && c + dc >= 0 && c + dc < 30 && !g.occ(r + dr, c + dc);
      const bool o = obs[g.geometry.linear({r, c})] != 0;
      if (!g.occ(r, c)) {
        EXPECT_FALSE(o) << r << "," << c;
      } else if (touches) {
        EXPECT_TRUE(o) << r << "," << c;
      }
    }
  SensorConfig sc;
  sc.max_range_m = 12.0;
  const LikelihoodField f(sc, t.view);
  // A free cell next to the box is 1 cell (0.1 m) from it: distance from centre to centre.
  EXPECT_NEAR(f.distance_m(g.geometry.linear({9, 9})), 0.1, 1e-6);
  EXPECT_GT(f.log_p(g.geometry.linear({9, 9})), f.log_p(g.geometry.linear({5, 5})));
}

}  // namespace
}  // namespace floorcast::mcl
