#include <gtest/gtest.h>

#include <opencv2/imgproc.hpp>

#include "steps.hpp"

namespace floorcast::maptools::plan_grid {
namespace {

TEST(PlanGridSteps, OuterOpeningIsClosedAndReportedInteriorStaysClear) {
  // A room at 1 cm with a 30 cm opening in its outer wall; closing openings up to 50 cm.
  const Frame fr{0.01, 300, 200, {0.0, 0.0}};
  cv::Mat fill(200, 300, CV_8UC1, cv::Scalar(0));
  cv::rectangle(fill, {20, 20}, {280, 180}, cv::Scalar(kWall), 3);
  cv::line(fill, {280, 85}, {280, 114}, cv::Scalar(0), 5);  // rows 85..114 open
  cv::Mat ink = fill.clone();
  const std::vector<cv::Point> seeds{{100, 100}};
  ASSERT_TRUE(fr.touches_edge(flood_from_seeds(fill, seeds)));
  const cv::Mat outside = outside_closure(fill, fr, 0, 0.5);
  const int f = pool_factor(fr);
  EXPECT_EQ(f, 2);
  EXPECT_EQ(outside.at<std::uint8_t>(100 / f, 100 / f), 0);  // the room is not outside
  EXPECT_NE(outside.at<std::uint8_t>(5 / f, 5 / f), 0);      // the margin is
  fill.setTo(0, fill == kFlood);
  apply_closure(fill, ink, outside, fr);
  EXPECT_EQ(fill.at<std::uint8_t>(5, 5), kClosed);
  EXPECT_EQ(ink.at<std::uint8_t>(5, 5), 255);
  EXPECT_EQ(fill.at<std::uint8_t>(100, 100), 0);
  EXPECT_FALSE(fr.touches_edge(flood_from_seeds(fill, seeds)));
  const auto closed = closed_openings(fill, fr);
  ASSERT_EQ(closed.size(), 1u);
  EXPECT_NEAR(closed[0].centre_m.x, 2.80, 0.06);
  EXPECT_NEAR(closed[0].centre_m.y, 1.00, 0.06);
}

}  // namespace
}  // namespace floorcast::maptools::plan_grid
