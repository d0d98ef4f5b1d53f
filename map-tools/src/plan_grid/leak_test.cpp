#include <gtest/gtest.h>

#include <opencv2/imgproc.hpp>

#include "steps.hpp"

namespace floorcast::maptools::plan_grid {
namespace {

TEST(PlanGridSteps, LeakNamesTheNarrowestOpeningAndWhereTheFloodLeaves) {
  // A 200 x 100 px room at 1 cm with a 10 px opening in its right wall, flooded out to the edge.
  const Frame fr{0.01, 240, 100, {0.0, 0.0}};
  cv::Mat fill(100, 240, CV_8UC1, cv::Scalar(0));
  cv::rectangle(fill, {10, 10}, {210, 90}, cv::Scalar(kWall), 2);
  cv::line(fill, {210, 45}, {210, 54}, cv::Scalar(0), 3);  // rows 45..54 open
  const std::vector<cv::Point> seeds{{60, 50}};
  EXPECT_TRUE(fr.touches_edge(flood_from_seeds(fill, seeds)));
  const Leak leak = find_leak(fill, fr, seeds, 0);
  EXPECT_NEAR(leak.location_m.x, 2.10, 0.05);
  EXPECT_NEAR(leak.location_m.y, 0.50, 0.05);
  EXPECT_NEAR(leak.width_m, 0.10, 0.04);
  // The first flooded edge pixel found scanning the top and bottom rows, then the sides.
  EXPECT_NEAR(leak.edge_m.y, 1.0 - 0.005, 1e-9);  // top row: the outside is flooded too
}

}  // namespace
}  // namespace floorcast::maptools::plan_grid
