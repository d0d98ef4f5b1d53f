#include <gtest/gtest.h>

#include <opencv2/imgproc.hpp>

#include "floorcast/core/error.hpp"
#include "steps.hpp"

namespace floorcast::maptools::plan_grid {
namespace {

TEST(PlanGridSteps, FloodFromSeedsUnitesBoxesAndTellsTheEdge) {
  // Two rooms side by side, the right one open to the drawing's right edge.
  cv::Mat fill(20, 40, CV_8UC1, cv::Scalar(0));
  cv::rectangle(fill, {2, 2}, {18, 17}, cv::Scalar(kWall));
  cv::rectangle(fill, {20, 2}, {45, 17}, cv::Scalar(kWall));
  const Frame fr{0.01, 40, 20, {0.0, 0.0}};
  cv::Mat a = fill.clone();
  const cv::Rect left = flood_from_seeds(a, {{10, 10}, {11, 11}});
  EXPECT_EQ(left, cv::Rect(3, 3, 15, 14));
  EXPECT_FALSE(fr.touches_edge(left));
  EXPECT_EQ(a.at<std::uint8_t>(10, 10), kFlood);
  const cv::Rect both = flood_from_seeds(a, {{10, 10}, {30, 10}});
  EXPECT_TRUE(fr.touches_edge(both));  // the right room reaches column 39
  EXPECT_EQ(both.x, 21);
}

TEST(PlanGridSteps, LargestEnclosedRegionSkipsRegionsTouchingTheEdge) {
  cv::Mat fill(30, 40, CV_8UC1, cv::Scalar(0));
  cv::rectangle(fill, {2, 2}, {10, 10}, cv::Scalar(kWall));   // small room
  cv::rectangle(fill, {14, 2}, {30, 20}, cv::Scalar(kWall));  // large room
  const Frame fr{0.01, 40, 30, {0.0, 0.0}};
  EXPECT_EQ(largest_enclosed_region(fill, fr), cv::Point(15, 3));  // its top row
  const Frame small{0.01, 5, 5, {0.0, 0.0}};
  EXPECT_FALSE(largest_enclosed_region(cv::Mat(5, 5, CV_8UC1, cv::Scalar(0)), small));
  // The candidates for a seed: the two rooms and the outside, largest first.
  const std::vector<FreeRegion> c = clear_regions(fill, fr, 10);
  ASSERT_EQ(c.size(), 3u);
  EXPECT_NEAR(c[1].area_m2, 15 * 17 * 1e-4, 1e-9);  // the large room's interior
  EXPECT_NEAR(c[2].area_m2, 7 * 7 * 1e-4, 1e-9);
  EXPECT_NEAR(c[2].centre_m.x, 0.065, 1e-9);
  EXPECT_EQ(clear_regions(fill, fr, 1).size(), 1u);
}

TEST(PlanGridSteps, EnclosedRegionsHoldingTheFootprintAreFilled) {
  // Two rooms 60 x 60 px, a wall interior 4 px wide and a pillar's interior 31 x 31 px: at 1 cm,
  // a disc of 15 cm fits the rooms and the pillar, but the pillar covers less than a disc of
  // 30 cm; the seeded room is flooded, the other one joins, the wall and the pillar stay.
  cv::Mat fill(120, 150, CV_8UC1, cv::Scalar(kWall));
  cv::rectangle(fill, {5, 5}, {64, 64}, cv::Scalar(0), cv::FILLED);
  cv::rectangle(fill, {80, 5}, {139, 64}, cv::Scalar(0), cv::FILLED);
  cv::rectangle(fill, {5, 70}, {139, 73}, cv::Scalar(0), cv::FILLED);
  cv::rectangle(fill, {20, 80}, {50, 110}, cv::Scalar(0), cv::FILLED);
  const Frame fr{0.01, 150, 120, {0.0, 0.0}};
  flood_from_seeds(fill, {{20, 20}});
  EXPECT_EQ(flood_enclosed_regions(fill, fr, 0.15), 1);
  EXPECT_EQ(fill.at<std::uint8_t>(30, 100), kFlood);
  EXPECT_EQ(fill.at<std::uint8_t>(71, 50), 0);
  EXPECT_EQ(fill.at<std::uint8_t>(95, 35), 0);
  const std::vector<FreeRegion> apart = flooded_regions(fill, fr);
  ASSERT_EQ(apart.size(), 1u);  // the second room, not connected to the first
  EXPECT_NEAR(apart[0].area_m2, 0.36, 1e-9);
  EXPECT_NEAR(apart[0].centre_m.x, 1.10, 1e-9);
  EXPECT_EQ(flood_enclosed_regions(fill, fr, 0.35), 0);  // nothing more fits a 35 cm disc
}

TEST(PlanGridSteps, TheFloodLogReportsWhatALabellingOfTheMaskDoes) {
  // Rooms of equal size (ties), a room inside the corridor's box, and regions flooded from seeds
  // and from the fill: the report from the log must be the labelling's, order included.
  cv::Mat fill(200, 300, CV_8UC1, cv::Scalar(kWall));
  cv::rectangle(fill, {5, 5}, {294, 20}, cv::Scalar(0), cv::FILLED);     // corridor, top
  cv::rectangle(fill, {5, 21}, {20, 194}, cv::Scalar(0), cv::FILLED);    // corridor, left
  cv::rectangle(fill, {5, 180}, {294, 194}, cv::Scalar(0), cv::FILLED);  // corridor, bottom
  std::vector<cv::Point> rooms;
  for (int i = 0; i < 6; ++i)
    for (int j = 0; j < 3; ++j) {
      const cv::Point tl(30 + 42 * i, 28 + 50 * j);
      const cv::Point br = tl + cv::Point(35 - (i == 2 ? 7 : 0), 40);
      cv::rectangle(fill, tl, br, cv::Scalar(0), cv::FILLED);
      rooms.push_back(tl + cv::Point(3, 3));
    }
  const Frame fr{0.01, 300, 200, {1.0, -2.0}};
  FloodLog log;
  cv::Mat logged = fill.clone();
  flood_from_seeds(logged, {{10, 100}, rooms[7], rooms[4]}, &log);
  EXPECT_EQ(flood_enclosed_regions(logged, fr, 0.05, &log), 16);
  ASSERT_EQ(log.size(), 19u);
  cv::Mat plain = fill.clone();
  flood_from_seeds(plain, {{10, 100}, rooms[7], rooms[4]});
  flood_enclosed_regions(plain, fr, 0.05);
  EXPECT_EQ(cv::countNonZero(logged != plain), 0);  // the same mask, through the marking
  const std::vector<FreeRegion> a = flooded_regions(plain, fr), b = flooded_regions(log, fr);
  ASSERT_EQ(a.size(), 18u);
  ASSERT_EQ(b.size(), a.size());
  for (std::size_t k = 0; k < a.size(); ++k) {
    EXPECT_EQ(a[k].centre_m.x, b[k].centre_m.x) << k;
    EXPECT_EQ(a[k].centre_m.y, b[k].centre_m.y) << k;
    EXPECT_EQ(a[k].area_m2, b[k].area_m2) << k;
  }
}

}  // namespace
}  // namespace floorcast::maptools::plan_grid
