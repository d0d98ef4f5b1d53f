#include <gtest/gtest.h>

#include <opencv2/imgcodecs.hpp>

#include "floorcast/core/error.hpp"
#include "steps.hpp"

namespace floorcast::maptools::plan_grid {
namespace {

std::string encode(const cv::Mat& m, const std::string& ext) {
  std::vector<std::uint8_t> buf;
  EXPECT_TRUE(cv::imencode(ext, m, buf));
  return {buf.begin(), buf.end()};
}

TEST(PlanGridSteps, DarknessOfGrayInPlaceAndOfColourFromTheSmallestChannel) {
  cv::Mat gray(3, 4, CV_8UC1, cv::Scalar(255));
  gray.at<std::uint8_t>(1, 2) = 55;
  const Darkness g = decode_darkness(encode(gray, ".png"), "g.png");
  EXPECT_EQ(g.mat.at<std::uint8_t>(1, 2), 200);
  EXPECT_EQ(g.mat.at<std::uint8_t>(0, 0), 0);
  EXPECT_EQ(g.mat.data, g.source.row(0));  // the decoder's buffer, kept alive by `source`

  cv::Mat cyan(2, 2, CV_8UC3, cv::Scalar(255, 255, 255));
  cyan.at<cv::Vec3b>(0, 1) = {255, 255, 0};  // BGR cyan: red channel 0
  const Darkness c = decode_darkness(encode(cyan, ".png"), "c.png");
  EXPECT_EQ(c.mat.type(), CV_8UC1);
  EXPECT_EQ(c.mat.at<std::uint8_t>(0, 1), 255);
  EXPECT_EQ(c.mat.at<std::uint8_t>(1, 1), 0);
  EXPECT_EQ(c.source.row(0), nullptr);  // the colour image is freed

  EXPECT_THROW(decode_darkness("not an image", "x.png"), core::Error);
}

TEST(PlanGridSteps, ThresholdKeepsDarknessFromTheFractionOn) {
  cv::Mat d(1, 4, CV_8UC1);
  d.at<std::uint8_t>(0, 0) = 89, d.at<std::uint8_t>(0, 1) = 90;  // ceil(0.35 * 255) = 90
  d.at<std::uint8_t>(0, 2) = 0, d.at<std::uint8_t>(0, 3) = 255;
  threshold_ink(d, 0.35);
  EXPECT_EQ(d.at<std::uint8_t>(0, 0), 0);
  EXPECT_EQ(d.at<std::uint8_t>(0, 1), 255);
  EXPECT_EQ(d.at<std::uint8_t>(0, 2), 0);
  EXPECT_EQ(d.at<std::uint8_t>(0, 3), 255);
}

}  // namespace
}  // namespace floorcast::maptools::plan_grid
