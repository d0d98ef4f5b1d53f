#include "floorcast/raycast/embree_scene.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "floorcast/casters/casters.hpp"
#include "floorcast/casters_testing/test_maps.hpp"

namespace floorcast::raycast {
namespace {

constexpr double kPi = std::numbers::pi;

TEST(EmbreeScene, AxisRaysInTheRoom) {
  const artifacts::OccupancyGrid grid(core::GridGeometry(60, 40, 0.05),
                                      artifacts::Cell::Free);  // 2 m x 3 m
  const EmbreeScene scene(casters::grid_boundary_segments(grid, casters::Border::Wall),
                          grid.geometry(), {});
  EXPECT_EQ(scene.segment_count(), 4u);
  const core::Vec2 p{0.525, 1.025};
  const core::Vec2 dirs[4] = {{1, 0}, {0, 1}, {-1, 0}, {0, -1}};
  const double expect[4] = {2 - 0.525, 3 - 1.025, 0.525, 1.025};
  for (int q = 0; q < 4; ++q) EXPECT_NEAR(scene.cast1(p, dirs[q], 12), expect[q], 1e-12);
  double out[16];
  scene.cast_same_origin16(p, dirs, 4, 12, out);
  for (int q = 0; q < 4; ++q) EXPECT_NEAR(out[q], expect[q], 1e-12);
  core::Vec2 origins[3] = {p, {1.975, 0.025}, {0.025, 2.975}};
  scene.cast_same_direction16(origins, 3, {1, 0}, 12, out);
  EXPECT_NEAR(out[0], 2 - 0.525, 1e-12);
  EXPECT_NEAR(out[1], 0.025, 1e-12);
  EXPECT_NEAR(out[2], 1.975, 1e-12);
  // Max range cap.
  EXPECT_DOUBLE_EQ(scene.cast1(p, {0, 1}, 1.0), 1.0);
}

// Every packet layout and flag set agrees with the exact DDA on a floor plan, entry by entry,
// once unsettled lanes are recast exactly (what TableCaster does).
TEST(EmbreeScene, AgreesWithTheExactTraversal) {
  const artifacts::OccupancyGrid grid = casters::testmaps::floor_plan(120, 100, 0.05, 5);
  const casters::GridDdaCaster dda(grid, casters::Border::Wall, 6.0);
  for (bool robust : {false, true}) {
    EmbreeTuning t;
    t.robust = robust;
    const EmbreeScene scene(casters::grid_boundary_segments(grid, casters::Border::Wall),
                            grid.geometry(), t);
    int n = 0, bad = 0, unsettled = 0;
    const core::GridGeometry& g = grid.geometry();
    for (int r = 0; r < g.rows(); r += 3)
      for (int c = 0; c < g.cols(); c += 16) {
        core::Vec2 origins[16];
        int m = 0;
        for (int i = 0; i < 16 && c + i < g.cols(); ++i)
          if (grid.at({r, c + i}) == artifacts::Cell::Free)
            origins[m++] = g.cell_center({r, c + i});
        for (int k = 0; k < 360; k += 7) {
          const core::Vec2 d{std::cos(k * kPi / 180), std::sin(k * kPi / 180)};
          double out[16];
          scene.cast_same_direction16(origins, m, d, 6.0, out);
          for (int i = 0; i < m; ++i) {
            ++n;
            const double exact = dda.cast(origins[i], d);
            const double single = scene.cast1(origins[i], d, 6.0);
            if (out[i] == kUnsettled) {
              ++unsettled;
              continue;
            }
            bad += std::abs(out[i] - exact) > 1e-9;
            if (single != kUnsettled) bad += std::abs(single - exact) > 1e-9;
          }
        }
      }
    EXPECT_GT(n, 10000);
    EXPECT_LE(bad, n / 10000) << "robust " << robust;
    EXPECT_LE(unsettled, n / 100);
  }
}

// The general path: arbitrary segments (a star-shaped room with a rotated square hole), every
// Embree answer settled or recast, against the brute-force SegmentCaster.
TEST(EmbreeScene, ArbitrarySegmentsAgreeWithBruteForce) {
  artifacts::PolygonWithHoles room;
  for (int i = 0; i < 14; ++i) {
    const double a = 2 * kPi * i / 14, r = (i % 2 ? 2.2 : 3.6);
    room.outer.push_back({5 + r * std::cos(a), 5 + r * std::sin(a)});
  }
  artifacts::Ring hole;
  for (int i = 3; i >= 0; --i) {
    const double a = 0.3 + kPi / 2 * i;
    hole.push_back({5.3 + 0.6 * std::cos(a), 4.8 + 0.6 * std::sin(a)});
  }
  room.holes = {hole};
  const core::GridGeometry extent(200, 200, 0.05);
  const auto segs = casters::polygon_segments({room}, &extent);
  const casters::SegmentCaster exact(segs, 12.0);
  const EmbreeScene scene(segs, extent, {});
  int n = 0, bad = 0, unsettled = 0;
  for (int r = 3; r < 200; r += 7)
    for (int c = 3; c < 200; c += 7) {
      const core::Vec2 p = extent.cell_center({r, c});
      if (!casters::inside(room, p)) continue;
      for (int k = 0; k < 360; k += 3) {
        const core::Vec2 d{std::cos(k * kPi / 180), std::sin(k * kPi / 180)};
        const double e = scene.cast1(p, d, 12.0);
        ++n;
        if (e == kUnsettled) {
          ++unsettled;
          continue;
        }
        bad += std::abs(e - exact.cast(p, d)) > 1e-9;
      }
    }
  EXPECT_GT(n, 20000);
  EXPECT_EQ(bad, 0);
  EXPECT_LE(unsettled, n / 100);
}

}  // namespace
}  // namespace floorcast::raycast
