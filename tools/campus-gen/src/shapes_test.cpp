#include "shapes.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "floorcast/core/error.hpp"

namespace floorcast::campus {
namespace {

TEST(ArcPoints, BulgeOneIsACounterClockwiseSemicircle) {
  // From (1, 0) to (-1, 0) counter-clockwise about the origin passes through (0, 1).
  const auto pts = arc_points({1, 0}, {-1, 0}, 1.0, 0.01);
  ASSERT_GT(pts.size(), 100u);
  for (core::Vec2 p : pts) EXPECT_NEAR(norm(p), 1.0, 1e-12);
  const core::Vec2 mid = pts[pts.size() / 2 - 1];
  EXPECT_GT(mid.y, 0.99);
  EXPECT_EQ(pts.back(), (core::Vec2{-1, 0}));
}

TEST(ArcPoints, NegativeBulgeTurnsClockwise) {
  const auto pts = arc_points({1, 0}, {-1, 0}, -1.0, 0.01);
  EXPECT_LT(pts[pts.size() / 2 - 1].y, -0.99);
}

TEST(Circle, FlattensToTheCircleWithCounterClockwiseArea) {
  const Polyline p = flatten(circle({2, 3}, 0.5), 0.005);
  for (core::Vec2 v : p) EXPECT_NEAR(norm(v - core::Vec2{2, 3}), 0.5, 1e-12);
  // Polygon area of a finely sampled circle, within the sampling error (chord 5 mm).
  EXPECT_NEAR(signed_area(p), std::numbers::pi * 0.25, 1e-3);
}

TEST(ArcBand, AreaIsTheAnnularSector) {
  const double a0 = 0.1, a1 = 1.9 * std::numbers::pi;  // more than 180 degrees: split in two
  const BulgeRing r = arc_band({0, 0}, 4.0, 4.3, a0, a1);
  const double expected = 0.5 * (a1 - a0) * (4.3 * 4.3 - 4.0 * 4.0);
  EXPECT_NEAR(signed_area(flatten(r, 0.002)), expected, 1e-3);
  for (const Vertex& v : r) EXPECT_LE(std::abs(v.bulge), 1.0 + 1e-12);
}

// Reference: the area of a rectangle union by sampling a fine lattice.
double sampled_area(Rect outline, const std::vector<Rect>& walls, bool free) {
  const double h = 0.01;
  double area = 0;
  for (double y = outline.y0 + h / 2; y < outline.y1; y += h) {
    for (double x = outline.x0 + h / 2; x < outline.x1; x += h) {
      bool w = false;
      for (const Rect& r : walls) w = w || (x > r.x0 && x < r.x1 && y > r.y0 && y < r.y1);
      if (w != free) area += h * h;
    }
  }
  return area;
}

double rings_area(const std::vector<Polyline>& rings) {
  double a = 0;
  for (const auto& r : rings) a += signed_area(r);  // holes count negative
  return a;
}

TEST(RectilinearPlan, TracesARoomWithADoorwayAndAPillar) {
  const Rect outline{0, 0, 4, 3};
  const std::vector<Rect> walls{
      {0, 0, 4, 0.3},      {0, 2.7, 4, 3},   {0, 0, 0.3, 3},
      {3.7, 0, 4, 1.0},    {3.7, 2.0, 4, 3},  // doorway y 1..2 on the east
      {1.8, 1.9, 2.2, 2.3}};                  // pillar
  const RectilinearPlan plan(outline, walls);
  EXPECT_EQ(plan.free_components(), 1);
  const auto free = plan.free_rings();
  ASSERT_EQ(free.size(), 2u);  // the outer boundary and the pillar's hole
  EXPECT_NEAR(rings_area(free), sampled_area(outline, walls, true), 1e-6);
  EXPECT_NEAR(rings_area(plan.wall_rings()), sampled_area(outline, walls, false), 1e-6);
  // The outer ring has 8 corners (rectangle with the doorway notch), the pillar 4.
  EXPECT_EQ(free[0].size() + free[1].size(), 12u);
  EXPECT_TRUE(plan.is_free({1.0, 1.0}, 0.3));
  EXPECT_FALSE(plan.is_free({2.0, 2.0}));
  EXPECT_FALSE(plan.is_free({1.0, 0.5}, 0.3));
}

TEST(RectilinearPlan, OverlappingWallsAreOneOutline) {
  const Rect outline{0, 0, 5, 5};
  const std::vector<Rect> walls{{1, 1, 3, 2}, {2, 1, 2.5, 4}, {1.5, 0.5, 2.2, 1.5}};
  const RectilinearPlan plan(outline, walls);
  EXPECT_EQ(plan.wall_rings().size(), 1u);
  EXPECT_NEAR(rings_area(plan.wall_rings()), sampled_area(outline, walls, false), 1e-6);
}

TEST(RectilinearPlan, ClosedRoomIsASecondComponent) {
  const Rect outline{0, 0, 5, 5};
  const RectilinearPlan plan(outline,
                             {{1, 1, 4, 1.2}, {1, 3.8, 4, 4}, {1, 1, 1.2, 4}, {3.8, 1, 4, 4}});
  EXPECT_EQ(plan.free_components(), 2);
}

TEST(RectilinearPlan, TouchingCornersAreRefused) {
  const RectilinearPlan plan({0, 0, 4, 4}, {{1, 1, 2, 2}, {2, 2, 3, 3}});
  EXPECT_THROW((void)plan.free_rings(), core::Error);
}

}  // namespace
}  // namespace floorcast::campus
