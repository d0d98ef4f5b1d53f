// Step 7a (close_openings_m > 0): closing the outer wall's openings after a leak.
#include <algorithm>
#include <cmath>
#include <opencv2/imgproc.hpp>

#include "pooling.hpp"
#include "steps.hpp"

namespace floorcast::maptools::plan_grid {

int pool_factor(const Frame& fr) { return std::max(1, int(std::lround(0.02 / fr.p))); }

// A ball of radius R (half the opening's clear width) rolled in from the drawing's edge cannot
// pass the openings up to `width_m`, so everything within R of where it can roll (a
// morphological opening of the outside) is outside. That region's edge runs along the walls'
// outer faces and spans each narrower opening with an arc of radius R (bulging at most
// R - sqrt(R^2 - w^2/4) past the outer face). It is marked as wall in `fill` and as ink
// (apply_closure); distance-based, it never reaches past a wall into the building.
// Returns the closed outside at block resolution.
cv::Mat outside_closure(const cv::Mat& fill, const Frame& fr, int gap_radius_px, double width_m) {
  const int f = pool_factor(fr);
  const double radius = std::max(1.0, (width_m / 2 - gap_radius_px * fr.p) / (f * fr.p));
  // Beyond the drawing's edge is open paper: pad by more than the ball, so it can roll past
  // an opening that lies on the edge itself.
  const int pad = int(std::ceil(radius)) + 2;
  cv::Mat walls = pool_any(fill, f, [](std::uint8_t v) { return v == kWall; }), clear;
  cv::bitwise_not(walls, walls);  // 255 where a block holds no wall
  cv::copyMakeBorder(walls, clear, pad, pad, pad, pad, cv::BORDER_CONSTANT, cv::Scalar(255));
  cv::Mat dist;
  cv::distanceTransform(clear, dist, cv::DIST_L2, cv::DIST_MASK_5);
  cv::Mat roll = dist > radius;  // where the ball's centre fits
  for (int c = 0; c < roll.cols; ++c)
    for (int r : {0, roll.rows - 1})
      if (roll.at<std::uint8_t>(r, c) == 255) cv::floodFill(roll, {c, r}, 128, nullptr, 0, 0, 4);
  for (int r = 0; r < roll.rows; ++r)
    for (int c : {0, roll.cols - 1})
      if (roll.at<std::uint8_t>(r, c) == 255) cv::floodFill(roll, {c, r}, 128, nullptr, 0, 0, 4);
  cv::Mat not_reached = roll != 128;
  cv::Mat to_outside;
  cv::distanceTransform(not_reached, to_outside, cv::DIST_L2, cv::DIST_MASK_5);
  // + 2 blocks: where the ball touches a dilated door jamb the two are tangent, and the
  // discrete cusp between them would leave a one-block channel.
  const cv::Mat outside = to_outside <= radius + 2;
  return outside(cv::Rect(pad, pad, clear.cols - 2 * pad, clear.rows - 2 * pad)).clone();
}

// Marks the closed outside's clear pixels (not the walls' dilation, so rooms along the outer
// walls keep their size) as kClosed in `fill` and as ink, which the growth never crosses.
void apply_closure(cv::Mat& fill, cv::Mat& ink, const cv::Mat& outside, const Frame& fr) {
  const int f = pool_factor(fr);
  for (int r = 0; r < fill.rows; ++r) {
    const std::uint8_t* o = outside.ptr<std::uint8_t>(r / f);
    std::uint8_t* fl = fill.ptr<std::uint8_t>(r);
    std::uint8_t* in = ink.ptr<std::uint8_t>(r);
    for (int c = 0; c < fill.cols; ++c)
      if (o[c / f] && fl[c] != kWall) fl[c] = kClosed, in[c] = 255;
  }
}

// Where the closed outside touches the seeds' new flood: one component per closed opening.
std::vector<ClosedOpening> closed_openings(const cv::Mat& fill, const Frame& fr) {
  const int f = pool_factor(fr);
  const cv::Mat flood = pool_any(fill, f, [](std::uint8_t v) { return v == kFlood; });
  const cv::Mat closed = pool_any(fill, f, [](std::uint8_t v) { return v == kClosed; });
  cv::Mat near_flood, touch;
  cv::dilate(flood, near_flood, cv::Mat());
  cv::bitwise_and(near_flood, closed, touch);
  cv::Mat labels, stats, centroids;
  const int n = cv::connectedComponentsWithStats(touch, labels, stats, centroids, 8, CV_32S);
  std::vector<ClosedOpening> out;
  for (int l = 1; l < n; ++l) {
    const double w =
        std::hypot(stats.at<int>(l, cv::CC_STAT_WIDTH), stats.at<int>(l, cv::CC_STAT_HEIGHT));
    out.push_back(
        {fr.to_map((centroids.at<double>(l, 0) + 0.5) * f, (centroids.at<double>(l, 1) + 0.5) * f),
         w * f * fr.p});
  }
  return out;
}

}  // namespace floorcast::maptools::plan_grid
