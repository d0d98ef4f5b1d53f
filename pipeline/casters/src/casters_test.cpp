#include "floorcast/casters/casters.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <random>

#include "floorcast/casters_testing/test_maps.hpp"
#include "floorcast/core/error.hpp"

namespace floorcast::casters {
namespace {

constexpr double kPi = std::numbers::pi;

// The most literal oracle of all: the ray against the closed square of EVERY blocking cell
// (and a ring of border cells around the grid). Only for tiny grids.
double brute_force(const artifacts::OccupancyGrid& g, Border border, double max_range, core::Vec2 p,
                   double th) {
  const core::GridGeometry& geo = g.geometry();
  const core::Vec2 d{std::cos(th), std::sin(th)};
  double best = max_range;
  const double res = geo.resolution_m();
  for (int r = -1; r <= geo.rows(); ++r)
    for (int c = -1; c <= geo.cols(); ++c) {
      const bool outside = !geo.contains({r, c});
      const bool b = outside ? border == Border::Wall : blocks(g.at({r, c}));
      if (!b) continue;
      const core::Vec2 lo = geo.cell_lower_left({r, c});
      best = std::min(best, ray_box(p, d, lo, lo + core::Vec2{res, res}));
    }
  return best;
}

TEST(RayPrimitives, BoxAndSegmentAreClosed) {
  // Touching a corner counts.
  EXPECT_NEAR(ray_box({0, 0}, {1, 1}, {1, 1}, {2, 2}), 1.0, 1e-15);
  EXPECT_EQ(ray_box({0, 0}, {1, 0}, {1, 1}, {2, 2}), INFINITY);
  EXPECT_EQ(ray_box({1.5, 1.5}, {1, 0}, {1, 1}, {2, 2}), 0.0);  // inside
  EXPECT_NEAR(ray_segment({0, 0}, {1, 0}, {{2, -1}, {2, 1}}), 2.0, 1e-15);
  EXPECT_NEAR(ray_segment({0, 0}, {1, 0}, {{2, 0}, {2, 1}}), 2.0, 1e-15);  // endpoint
  EXPECT_EQ(ray_segment({0, 0}, {1, 0}, {{-2, -1}, {-2, 1}}), INFINITY);   // behind
  EXPECT_NEAR(ray_segment({0, 0}, {1, 0}, {{3, 0}, {5, 0}}), 3.0, 1e-15);  // collinear
  EXPECT_EQ(ray_segment({0, 0}, {1, 0}, {{3, 1}, {5, 1}}), INFINITY);      // parallel
}

// The analytic room of the issue: 2 m x 3 m inside, the border as its wall, 5 cm cells.
class RoomTest : public ::testing::Test {
 protected:
  artifacts::OccupancyGrid grid{core::GridGeometry(60, 40, 0.05), artifacts::Cell::Free};
};

TEST_F(RoomTest, AxisRaysMatchTheWallsExactly) {
  const ReferenceGridCaster ref(grid, Border::Wall, 12.0);
  const GridDdaCaster dda(grid, Border::Wall, 12.0);
  const core::GridGeometry& g = grid.geometry();
  for (int r = 0; r < g.rows(); ++r)
    for (int c = 0; c < g.cols(); ++c) {
      const core::Vec2 p = g.cell_center({r, c});
      const double expect[4] = {2.0 - p.x, 3.0 - p.y, p.x, p.y};
      for (int q = 0; q < 4; ++q) {
        const double th = q * kPi / 2;
        ASSERT_NEAR(ref.range_m(p, th), expect[q], 1e-9) << r << "," << c << " q" << q;
        ASSERT_NEAR(dda.range_m(p, th), expect[q], 1e-9) << r << "," << c << " q" << q;
      }
    }
}

TEST_F(RoomTest, MaxRangeCapsAndBorderCanBeOpen) {
  const GridDdaCaster capped(grid, Border::Wall, 1.0);
  const ReferenceGridCaster ref_capped(grid, Border::Wall, 1.0);
  const core::Vec2 p = grid.geometry().cell_center({30, 20});  // (1.025, 1.525)
  EXPECT_DOUBLE_EQ(capped.range_m(p, kPi / 2), 1.0);
  EXPECT_DOUBLE_EQ(ref_capped.range_m(p, kPi / 2), 1.0);
  EXPECT_NEAR(capped.range_m(p, 0), 2.0 - 1.025, 1e-12);
  const GridDdaCaster open(grid, Border::MaxRange, 12.0);
  const ReferenceGridCaster ref_open(grid, Border::MaxRange, 12.0);
  for (double th : {0.0, 0.3, 1.0, 2.5, 4.0}) {
    EXPECT_DOUBLE_EQ(open.range_m(p, th), 12.0);
    EXPECT_DOUBLE_EQ(ref_open.range_m(p, th), 12.0);
  }
}

TEST(Casters, OriginInsideAnObstacleReadsZero) {
  artifacts::OccupancyGrid g = testmaps::room(10, 10, 0.1);
  g.set({5, 5}, artifacts::Cell::Unknown);
  const ReferenceGridCaster ref(g, Border::Wall, 5.0);
  const GridDdaCaster dda(g, Border::Wall, 5.0);
  for (core::CellIndex c : {core::CellIndex{0, 0}, core::CellIndex{5, 5}, core::CellIndex{9, 3}}) {
    EXPECT_EQ(ref.range_m(g.geometry().cell_center(c), 0.7), 0.0);
    EXPECT_EQ(dda.range_m(g.geometry().cell_center(c), 0.7), 0.0);
  }
  // Unknown stops rays like Occupied: from (5, 2) eastward the unknown cell at col 5 is hit.
  EXPECT_NEAR(dda.range_m(g.geometry().cell_center({5, 2}), 0.0), 0.25, 1e-12);
}

// Two blocking cells touching at a corner: every ray through that corner must stop there.
TEST(Casters, NoLeakBetweenCellsTouchingAtACorner) {
  const double res = 0.05;
  for (int quadrant = 0; quadrant < 4; ++quadrant) {
    artifacts::OccupancyGrid g(core::GridGeometry(20, 20, res), artifacts::Cell::Free);
    const int sx = (quadrant == 0 || quadrant == 3) ? 1 : -1;
    const int sy = quadrant < 2 ? 1 : -1;
    // The ray from the centre of (10, 10) at 45 + 90 q degrees passes the corner shared by
    // (10, 10), (10, 10 + sx), (10 + sy, 10), (10 + sy, 10 + sx); block the two side cells.
    g.set({10, 10 + sx}, artifacts::Cell::Occupied);
    g.set({10 + sy, 10}, artifacts::Cell::Occupied);
    const double th = kPi / 4 + quadrant * kPi / 2;
    const core::Vec2 p = g.geometry().cell_center({10, 10});
    const double expect = std::sqrt(2.0) * res / 2;
    EXPECT_NEAR(ReferenceGridCaster(g, Border::Wall, 12).range_m(p, th), expect, 1e-12);
    EXPECT_NEAR(GridDdaCaster(g, Border::Wall, 12).range_m(p, th), expect, 1e-12);
    // The same from further back, through a chain of corners.
    const core::Vec2 q = g.geometry().cell_center({10 - 3 * sy, 10 - 3 * sx});
    EXPECT_NEAR(GridDdaCaster(g, Border::Wall, 12).range_m(q, th),
                3 * std::sqrt(2.0) * res + expect, 1e-12);
    EXPECT_NEAR(ReferenceGridCaster(g, Border::Wall, 12).range_m(q, th),
                3 * std::sqrt(2.0) * res + expect, 1e-12);
  }
}

// A diagonal "staircase" wall (cells touching only at corners) must be opaque at every angle.
TEST(Casters, StaircaseWallIsOpaque) {
  artifacts::OccupancyGrid g(core::GridGeometry(40, 40, 0.05), artifacts::Cell::Free);
  for (int i = 0; i < 40; ++i) g.set({i, 39 - i}, artifacts::Cell::Occupied);  // anti-diagonal
  const GridDdaCaster dda(g, Border::MaxRange, 12);
  const ReferenceGridCaster ref(g, Border::MaxRange, 12);
  const core::Vec2 p = g.geometry().cell_center({5, 5});
  for (int k = 0; k < 360; ++k) {
    const double th = k * kPi / 180;
    const double r = dda.range_m(p, th);
    const core::Vec2 end = p + r * core::Vec2{std::cos(th), std::sin(th)};
    // Hits at the staircase or still inside the lower-left triangle (range capped by the grid
    // only in directions away from it).
    if (std::cos(th) > 0.01 && std::sin(th) > 0.01) {
      ASSERT_LT(r, 2.0) << "ray at " << k << " deg leaked to " << end.x << "," << end.y;
    }
    ASSERT_NEAR(r, ref.range_m(p, th), 1e-9) << k;
  }
}

// Random small maps: the DDA and the 5 x 5 reference agree with the all-squares brute force.
TEST(Casters, AgreeWithBruteForceOnRandomMaps) {
  std::mt19937_64 rng(7);
  int compared = 0, graze = 0;
  for (int m = 0; m < 8; ++m) {
    artifacts::OccupancyGrid g(core::GridGeometry(18, 23, 0.1, {-1.0, 2.0}), artifacts::Cell::Free);
    std::bernoulli_distribution occ(0.08 + 0.02 * m), unk(0.02);
    for (int r = 0; r < 18; ++r)
      for (int c = 0; c < 23; ++c)
        g.set({r, c}, occ(rng) ? artifacts::Cell::Occupied
                               : (unk(rng) ? artifacts::Cell::Unknown : artifacts::Cell::Free));
    const Border border = m % 2 ? Border::Wall : Border::MaxRange;
    const ReferenceGridCaster ref(g, border, 3.0);
    const GridDdaCaster dda(g, border, 3.0);
    for (int r = 0; r < 18; ++r)
      for (int c = 0; c < 23; ++c) {
        const core::Vec2 p = g.geometry().cell_center({r, c});
        for (int k = 0; k < 48; ++k) {  // 7.5 degrees: 45, 90, ... included
          const double th = k * 2 * kPi / 48;
          const double bf = brute_force(g, border, 3.0, p, th);
          const double a = ref.range_m(p, th), b = dda.range_m(p, th);
          ++compared;
          if (std::abs(a - bf) > 1e-9 || std::abs(b - bf) > 1e-9) {
            // Allowed only for rays that graze a corner (the range jumps under a 1e-9 m shift).
            const core::Vec2 side{-std::sin(th) * 1e-9, std::cos(th) * 1e-9};
            const double s1 = brute_force(g, border, 3.0, p + side, th);
            const double s2 = brute_force(g, border, 3.0, p - side, th);
            ASSERT_TRUE(std::abs(s1 - bf) > 1e-6 || std::abs(s2 - bf) > 1e-6)
                << "map " << m << " cell " << r << "," << c << " k " << k << ": brute " << bf
                << " ref " << a << " dda " << b;
            ++graze;
          }
        }
      }
  }
  EXPECT_LT(graze, compared / 10000) << graze << " of " << compared;
}

TEST(Casters, SegmentCasterOnAPolygonRoomWithAHole) {
  artifacts::PolygonWithHoles room;
  room.outer = {{0, 0}, {4, 0}, {4, 3}, {0, 3}};
  room.holes = {{{1, 1}, {1, 2}, {2, 2}, {2, 1}}};  // clockwise
  const SegmentCaster s(polygon_segments({room}), 12.0,
                        [room](core::Vec2 p) { return inside(room, p); });
  EXPECT_NEAR(s.range_m({0.5, 1.5}, 0), 0.5, 1e-12);
  EXPECT_NEAR(s.range_m({3.0, 1.5}, kPi), 1.0, 1e-12);
  EXPECT_NEAR(s.range_m({3.0, 1.5}, 0), 1.0, 1e-12);
  EXPECT_NEAR(s.range_m({3.0, 0.5}, kPi / 2), 2.5, 1e-12);
  EXPECT_NEAR(s.range_m({0.5, 0.5}, kPi / 4), std::sqrt(0.5), 1e-12);  // hole's corner
  EXPECT_EQ(s.range_m({1.5, 1.5}, 0), 0.0);                            // inside the hole: not free
  EXPECT_EQ(s.range_m({5, 5}, 0), 0.0);                                // outside
}

TEST(Casters, RejectBadMaxRange) {
  const artifacts::OccupancyGrid g = testmaps::room(5, 5, 0.1);
  EXPECT_THROW({ GridDdaCaster c(g, Border::Wall, 0.0); }, core::Error);
  EXPECT_THROW({ ReferenceGridCaster c(g, Border::Wall, NAN); }, core::Error);
  EXPECT_THROW({ SegmentCaster c({}, -1.0); }, core::Error);
}

}  // namespace
}  // namespace floorcast::casters
