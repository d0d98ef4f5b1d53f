#include <gtest/gtest.h>

#include <opencv2/imgproc.hpp>

#include "steps.hpp"

namespace floorcast::maptools::plan_grid {
namespace {

TEST(PlanGridSteps, SpecksSmallerThanTheSizeGoWallsAndTouchingSpecksStay) {
  cv::Mat ink(60, 80, CV_8UC1, cv::Scalar(0));
  cv::rectangle(ink, {10, 10}, {11, 11}, cv::Scalar(255), cv::FILLED);  // 2 x 2 speck
  cv::rectangle(ink, {40, 10}, {44, 14}, cv::Scalar(255), cv::FILLED);  // 5 x 5: stays
  cv::line(ink, {5, 40}, {75, 40}, cv::Scalar(255));                    // a wall
  ink.at<std::uint8_t>(41, 30) = 255;                                   // touching the wall
  const cv::Mat before = ink.clone();
  EXPECT_EQ(remove_specks(ink, 4), 1);
  EXPECT_EQ(ink.at<std::uint8_t>(10, 10), 0);
  EXPECT_EQ(ink.at<std::uint8_t>(11, 11), 0);
  EXPECT_EQ(cv::countNonZero(before != ink), 4);
  EXPECT_EQ(ink.at<std::uint8_t>(41, 30), 255);
  EXPECT_EQ(remove_specks(ink, 1), 0);  // nothing is smaller than one pixel
}

}  // namespace
}  // namespace floorcast::maptools::plan_grid
