#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <opencv2/imgproc.hpp>

#include "steps.hpp"

namespace floorcast::maptools::plan_grid {
namespace {

// A 1 cm print, 600 x 400 px: a wall 15 cm thick (two faces and the jambs' end caps) across the
// middle with a 90 cm doorway, rotated by `deg` about the centre. With `door`, the leaf stands
// open at 90 degrees from the hinge (the left jamb, upper face) and the arc sweeps to the right
// jamb; with `loose_arc`, a quarter arc in the open about a centre that touches nothing.
cv::Mat drawing(double deg, bool door, bool loose_arc = false) {
  cv::Mat ink(400, 600, CV_8UC1, cv::Scalar(0));
  const double a = deg * std::numbers::pi / 180, ca = std::cos(a), sa = std::sin(a);
  auto at = [&](double x, double y) {  // drawing coordinates (cm, y down) about (300, 200)
    return cv::Point(int(std::lround(300 + ca * (x - 300) - sa * (y - 200))),
                     int(std::lround(200 + sa * (x - 300) + ca * (y - 200))));
  };
  auto line = [&](double x0, double y0, double x1, double y1) {
    cv::line(ink, at(x0, y0), at(x1, y1), cv::Scalar(255), 2, cv::LINE_8);
  };
  const double top = 200, bottom = 215, l = 250, r = 340;
  line(-400, top, l, top), line(-400, bottom, l, bottom), line(l, top, l, bottom);
  line(r, top, 1000, top), line(r, bottom, 1000, bottom), line(r, top, r, bottom);
  auto arc = [&](double cx, double cy, double rad, double from, double to) {
    std::vector<cv::Point> pts;
    for (int i = 0; i <= 60; ++i) {
      const double t = (from + (to - from) * i / 60.0) * std::numbers::pi / 180;
      pts.push_back(at(cx + rad * std::cos(t), cy + rad * std::sin(t)));
    }
    cv::polylines(ink, pts, false, cv::Scalar(255), 1, cv::LINE_8);
  };
  if (door) {
    line(l, top, l, top - 90);  // the leaf, open, into the upper room
    arc(l, top, 90, -90, 0);    // from the leaf's end to the right jamb
  }
  if (loose_arc) arc(450, 100, 70, -90, 0);
  return ink;
}

// Whether the rooms above and below the wall connect (4-connected paper).
bool connected(const cv::Mat& ink, double deg) {
  cv::Mat fill = ink.clone();
  const double a = deg * std::numbers::pi / 180;
  auto at = [&](double x, double y) {
    return cv::Point(int(std::lround(300 + std::cos(a) * (x - 300) - std::sin(a) * (y - 200))),
                     int(std::lround(200 + std::sin(a) * (x - 300) + std::cos(a) * (y - 200))));
  };
  cv::floodFill(fill, at(150, 100), cv::Scalar(128), nullptr, 0, 0, 4);
  return fill.at<std::uint8_t>(at(300, 300)) == 128;
}

TEST(PlanGridSteps, DoorSymbolsInTheWallColourAreOpened) {
  const Frame fr{0.01, 600, 400, {0.0, 0.0}};
  for (double deg : {0.0, 30.0, 90.0, 200.0}) {
    cv::Mat ink = drawing(deg, true);
    ASSERT_FALSE(connected(ink, deg)) << deg;  // leaf and arc close the doorway
    const std::vector<DoorSymbol> doors = find_doors(ink, fr);
    ASSERT_EQ(doors.size(), 1u) << deg;
    EXPECT_NEAR(doors[0].radius, 90, 6) << deg;
    const cv::Mat walls = drawing(deg, false);
    EXPECT_EQ(open_doors(ink, fr), 1) << deg;
    EXPECT_TRUE(connected(ink, deg)) << deg;
    // The walls keep every pixel; only the door's ink is gone (a stub at the jambs may stay).
    cv::Mat lost;
    cv::bitwise_and(walls, ~ink, lost);
    EXPECT_EQ(cv::countNonZero(lost), 0) << deg;
    cv::Mat left;
    cv::bitwise_and(ink, ~walls, left);
    EXPECT_LT(cv::countNonZero(left), 60) << deg;
  }
}

TEST(PlanGridSteps, WallsAndLooseArcsAreNotDoors) {
  const Frame fr{0.01, 600, 400, {0.0, 0.0}};
  cv::Mat walls = drawing(0, false, true);
  const cv::Mat before = walls.clone();
  EXPECT_TRUE(find_doors(walls, fr).empty());
  EXPECT_EQ(open_doors(walls, fr), 0);
  EXPECT_EQ(cv::countNonZero(walls != before), 0);
}

}  // namespace
}  // namespace floorcast::maptools::plan_grid
