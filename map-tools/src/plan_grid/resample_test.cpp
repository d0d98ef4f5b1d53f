#include <gtest/gtest.h>

#include <opencv2/imgcodecs.hpp>

#include "floorcast/core/error.hpp"
#include "floorcast/maptools/plan_grid.hpp"
#include "steps.hpp"

namespace floorcast::maptools {
namespace {

TEST(ResampleGrid, OccupiedBeatsUnknownBeatsFreeAndEdgesAreWalls) {
  artifacts::OccupancyGrid g(core::GridGeometry(4, 5, 0.05, {1.0, 2.0}), artifacts::Cell::Free);
  g.set({0, 0}, artifacts::Cell::Occupied);
  g.set({0, 1}, artifacts::Cell::Unknown);  // same coarse cell as (0, 0): occupied wins
  g.set({2, 2}, artifacts::Cell::Unknown);
  const artifacts::OccupancyGrid c = resample_grid(g, 0.1);
  ASSERT_EQ(c.geometry().rows(), 2);
  ASSERT_EQ(c.geometry().cols(), 3);  // 5 cells of 5 cm -> 3 of 10 cm, the last half outside
  EXPECT_EQ(c.geometry().origin_m(), (core::Vec2{1.0, 2.0}));
  EXPECT_EQ(c.at({0, 0}), artifacts::Cell::Occupied);
  EXPECT_EQ(c.at({0, 1}), artifacts::Cell::Free);
  EXPECT_EQ(c.at({1, 1}), artifacts::Cell::Unknown);
  EXPECT_EQ(c.at({1, 0}), artifacts::Cell::Free);
  EXPECT_EQ(c.at({0, 2}), artifacts::Cell::Occupied);  // reaches past the grid
  EXPECT_THROW(resample_grid(g, 0.01), core::Error);
}

TEST(PlanGridSteps, CellRangesCoverEveryUnitAndMarkCellsPastTheEnd) {
  const auto r = plan_grid::cell_ranges(3, 2.5);  // 7.5 units per 3 cells
  ASSERT_EQ(r.size(), 3u);
  EXPECT_EQ(r[0], (std::pair<int, int>{0, 3}));
  EXPECT_EQ(r[1], (std::pair<int, int>{2, 5}));
  EXPECT_EQ(r[2], (std::pair<int, int>{5, 8}));
  EXPECT_EQ(plan_grid::cell_ranges(2, 1.0)[1], (std::pair<int, int>{1, 2}));
}

TEST(PlanGridSteps, ResampleFreeNeedsEveryPixelFreeAndFlipsRows) {
  // 4 x 6 pixels of 1 cm, 2 cm cells: image row 0 is the grid's top row.
  cv::Mat free(4, 6, CV_8UC1, cv::Scalar(255));
  free.at<std::uint8_t>(0, 0) = 0;  // top-left pixel
  const plan_grid::Frame fr{0.01, 6, 4, {1.0, 2.0}};
  const artifacts::OccupancyGrid g = plan_grid::resample_free(free, fr, 0.02);
  ASSERT_EQ(g.geometry().rows(), 2);
  ASSERT_EQ(g.geometry().cols(), 3);
  EXPECT_EQ(g.geometry().origin_m(), (core::Vec2{1.0, 2.0}));
  EXPECT_EQ(g.at({1, 0}), artifacts::Cell::Occupied);
  EXPECT_EQ(g.at({0, 0}), artifacts::Cell::Free);
  EXPECT_EQ(g.at({1, 2}), artifacts::Cell::Free);
  // 3 cm cells: the last column reaches past the image and is occupied.
  const artifacts::OccupancyGrid h = plan_grid::resample_free(free, fr, 0.04);
  EXPECT_EQ(h.geometry().cols(), 2);
  EXPECT_EQ(h.at({0, 1}), artifacts::Cell::Occupied);
}

}  // namespace
}  // namespace floorcast::maptools
