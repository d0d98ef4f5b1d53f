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
  EXPECT_EQ(largest_enclosed_region(fill, fr, "p.png"), cv::Point(15, 3));  // its top row
  EXPECT_THROW(largest_enclosed_region(cv::Mat(5, 5, CV_8UC1, cv::Scalar(0)), fr, "p.png"),
               core::Error);
}

}  // namespace
}  // namespace floorcast::maptools::plan_grid
