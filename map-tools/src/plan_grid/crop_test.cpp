#include <gtest/gtest.h>

#include "floorcast/core/error.hpp"
#include "steps.hpp"

namespace floorcast::maptools::plan_grid {
namespace {

TEST(PlanGridSteps, WindowIsTheInksExtentOrTheWholeImage) {
  cv::Mat ink(20, 30, CV_8UC1, cv::Scalar(0));
  ink.at<std::uint8_t>(3, 4) = 255;
  ink.at<std::uint8_t>(10, 25) = 255;
  EXPECT_EQ(drawing_window(ink, true, "p.png", 0.35, 0), cv::Rect(4, 3, 22, 8));
  EXPECT_EQ(drawing_window(ink, false, "p.png", 0.35, 0), cv::Rect(0, 0, 30, 20));
  try {
    drawing_window(cv::Mat(5, 5, CV_8UC1, cv::Scalar(0)), true, "blank.png", 0.35, 2);
    FAIL() << "no throw";
  } catch (const core::Error& e) {
    EXPECT_NE(std::string(e.what()).find("blank.png: no drawing found"), std::string::npos);
    EXPECT_NE(std::string(e.what()).find("2 specks"), std::string::npos);
  }
}

}  // namespace
}  // namespace floorcast::maptools::plan_grid
