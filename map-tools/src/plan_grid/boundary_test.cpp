#include <gtest/gtest.h>

#include "steps.hpp"

namespace floorcast::maptools::plan_grid {
namespace {

TEST(PlanGridSteps, BoundaryMakesTheOutsideAndTheRingInk) {
  // 40 x 30 px at 1 cm, origin (1, 2) m; ring from 10 to 30 px across, 5 to 25 px up.
  cv::Mat ink(30, 40, CV_8UC1, cv::Scalar(0));
  const Frame fr{0.01, 40, 30, {1.0, 2.0}};
  const artifacts::Ring ring{{1.10, 2.05}, {1.30, 2.05}, {1.30, 2.25}, {1.10, 2.25}};
  draw_boundary(ink, ring, fr);
  EXPECT_EQ(ink.at<std::uint8_t>(15, 20), 0);    // inside
  EXPECT_EQ(ink.at<std::uint8_t>(15, 2), 255);   // left of the ring
  EXPECT_EQ(ink.at<std::uint8_t>(28, 20), 255);  // below it (image rows grow down)
  // The ring itself is ink: the first clear pixel of the row lies past x = 1.10 m (column 10).
  int first_clear = 0;
  while (ink.at<std::uint8_t>(15, first_clear)) ++first_clear;
  EXPECT_GE(first_clear, 10);
  EXPECT_LE(first_clear, 11);
}

}  // namespace
}  // namespace floorcast::maptools::plan_grid
