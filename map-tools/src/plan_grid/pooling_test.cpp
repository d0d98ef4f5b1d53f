#include "pooling.hpp"

#include <gtest/gtest.h>

namespace floorcast::maptools::plan_grid {
namespace {

TEST(PlanGridSteps, PoolAnyMarksBlocksHoldingAHitIncludingPartialEdgeBlocks) {
  cv::Mat m(5, 7, CV_8UC1, cv::Scalar(0));
  m.at<std::uint8_t>(0, 0) = 9;
  m.at<std::uint8_t>(4, 6) = 9;  // alone in the partial bottom-right block
  m.at<std::uint8_t>(2, 3) = 7;
  const cv::Mat p = pool_any(m, 3, [](std::uint8_t v) { return v == 9; });
  ASSERT_EQ(p.rows, 2);
  ASSERT_EQ(p.cols, 3);
  EXPECT_EQ(p.at<std::uint8_t>(0, 0), 255);
  EXPECT_EQ(p.at<std::uint8_t>(0, 1), 0);  // holds only a 7
  EXPECT_EQ(p.at<std::uint8_t>(1, 2), 255);
  EXPECT_EQ(cv::countNonZero(p), 2);
  EXPECT_EQ(cv::countNonZero(pool_any(m, 1, [](std::uint8_t v) { return v != 0; })), 3);
}

}  // namespace
}  // namespace floorcast::maptools::plan_grid
