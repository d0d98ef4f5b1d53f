#include <gtest/gtest.h>

#include <opencv2/imgproc.hpp>

#include "floorcast/core/error.hpp"
#include "steps.hpp"

namespace floorcast::maptools::plan_grid {
namespace {

TEST(PlanGridSteps, GapsUpToTwiceTheRadiusAreSealed) {
  EXPECT_EQ(gap_radius_px(0.05, 0.01), 3);  // ceil(2.5)
  EXPECT_EQ(gap_radius_px(0.04, 0.01), 2);
  EXPECT_EQ(gap_radius_px(0.0, 0.01), 0);
  cv::Mat ink(20, 40, CV_8UC1, cv::Scalar(0));
  cv::line(ink, {0, 10}, {15, 10}, cv::Scalar(255));
  cv::line(ink, {20, 10}, {39, 10}, cv::Scalar(255));  // a 4 px break at columns 16..19
  const cv::Mat fill = close_gaps(ink, 2);
  for (int c = 16; c < 20; ++c) EXPECT_EQ(fill.at<std::uint8_t>(10, c), kWall) << c;
  EXPECT_EQ(fill.at<std::uint8_t>(13, 5), 0);
  EXPECT_EQ(cv::countNonZero(close_gaps(ink, 0) != ink), 0);
}

TEST(PlanGridSteps, SeedsMoveOffTheDilationAndBadSeedsNameThePixel) {
  cv::Mat ink(30, 30, CV_8UC1, cv::Scalar(0));
  cv::line(ink, {0, 10}, {29, 10}, cv::Scalar(255));
  const cv::Mat fill = close_gaps(ink, 2);
  const Frame fr{0.01, 30, 30, {0.0, 0.0}};
  // (0.155, 0.185) m is pixel (15, 11): next to the wall, inside its dilation.
  const auto px = place_seeds({{0.155, 0.185}}, ink, fill, fr, 2, {0, 0}, 0.04, "p.png");
  ASSERT_EQ(px.size(), 1u);
  EXPECT_EQ(px[0], cv::Point(15, 13));
  EXPECT_EQ(fill.at<std::uint8_t>(px[0]), 0);
  try {
    place_seeds({{0.155, 0.195}}, ink, fill, fr, 2, {100, 200}, 0.04, "p.png");  // pixel (15, 10)
    FAIL() << "no throw";
  } catch (const core::Error& e) {
    EXPECT_NE(std::string(e.what()).find("inside a wall (pixel column 115, row 210"),
              std::string::npos)
        << e.what();
  }
  EXPECT_THROW(place_seeds({{0.5, 0.1}}, ink, fill, fr, 2, {0, 0}, 0.04, "p.png"), core::Error);
}

}  // namespace
}  // namespace floorcast::maptools::plan_grid
