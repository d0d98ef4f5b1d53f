#include <gtest/gtest.h>

#include <opencv2/imgproc.hpp>

#include "steps.hpp"

namespace floorcast::maptools::plan_grid {
namespace {

TEST(PlanGridSteps, GrowthRestoresTheDilatedBandButNeverCrossesInk) {
  cv::Mat ink(20, 20, CV_8UC1, cv::Scalar(0));
  cv::line(ink, {10, 0}, {10, 19}, cv::Scalar(255));
  cv::Mat fill = close_gaps(ink, 2);
  fill.setTo(kFlood, fill == 0);  // everything clear is flooded, the band of kWall stays
  const cv::Mat free = grow_flood(fill, ink, 2);
  EXPECT_EQ(free.at<std::uint8_t>(5, 8), 255);  // the band grew back
  EXPECT_EQ(free.at<std::uint8_t>(5, 9), 255);
  EXPECT_EQ(free.at<std::uint8_t>(5, 10), 0);  // the ink stays
  EXPECT_EQ(free.at<std::uint8_t>(5, 11), 255);
  cv::Mat none = close_gaps(ink, 2);
  none.setTo(kFlood, none == 0);
  EXPECT_EQ(grow_flood(none, ink, 0).at<std::uint8_t>(5, 9), 0);  // r = 0: no growth
}

}  // namespace
}  // namespace floorcast::maptools::plan_grid
