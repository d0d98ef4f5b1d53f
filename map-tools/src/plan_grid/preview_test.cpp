#include <gtest/gtest.h>

#include <opencv2/imgcodecs.hpp>

#include "floorcast/core/error.hpp"
#include "floorcast/maptools/plan_grid.hpp"
#include "steps.hpp"

namespace floorcast::maptools {
namespace {

TEST(GridPreview, IsAPngOfTheGridMagnified) {
  artifacts::OccupancyGrid g(core::GridGeometry(10, 20, 0.05), artifacts::Cell::Free);
  g.set({0, 0}, artifacts::Cell::Occupied);
  g.set({9, 19}, artifacts::Cell::Unknown);
  const std::string png = render_grid_preview(g, {{0.5, 0.25}}, Leak{{0.2, 0.2}, 0.1, {0.0, 0.2}});
  const cv::Mat img = cv::imdecode(
      cv::Mat(1, int(png.size()), CV_8UC1, const_cast<char*>(png.data())), cv::IMREAD_COLOR);
  ASSERT_FALSE(img.empty());
  const int s = img.cols / 20;
  EXPECT_EQ(img.rows, 10 * s);
  EXPECT_GT(s, 1);
  EXPECT_EQ(img.at<cv::Vec3b>(img.rows - 1, 0), cv::Vec3b(60, 60, 60));     // occupied, bottom-left
  EXPECT_EQ(img.at<cv::Vec3b>(0, img.cols - 1), cv::Vec3b(170, 150, 150));  // unknown, top-right
}

}  // namespace
}  // namespace floorcast::maptools
