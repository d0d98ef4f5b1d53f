// Step 5: the boundary ring closes the outline.
#include <algorithm>
#include <cmath>
#include <opencv2/imgproc.hpp>

#include "steps.hpp"

namespace floorcast::maptools::plan_grid {

void draw_boundary(cv::Mat& ink, const artifacts::Ring& ring, const Frame& fr) {
  // Everything outside the ring is obstacle, and the ring itself is a wall. fillPoly with
  // 8 fractional bits keeps sub-pixel vertex positions.
  constexpr int kShift = 8;
  std::vector<cv::Point> pts;
  for (const core::Vec2& v : ring) {
    // OpenCV puts pixel centres at integer coordinates, ours at +0.5. A ring running along
    // the drawing's extent (the usual outline) is clamped onto the edge pixels.
    const cv::Point2d q = fr.to_image(v);
    const double x = std::clamp(q.x - 0.5, 0.0, fr.w - 1.0),
                 y = std::clamp(q.y - 0.5, 0.0, fr.h - 1.0);
    pts.emplace_back(int(std::lround(x * (1 << kShift))), int(std::lround(y * (1 << kShift))));
  }
  cv::Mat inside(ink.size(), CV_8UC1, cv::Scalar(0));
  cv::fillPoly(inside, std::vector<std::vector<cv::Point>>{pts}, cv::Scalar(255), cv::LINE_8,
               kShift);
  cv::polylines(inside, std::vector<std::vector<cv::Point>>{pts}, true, cv::Scalar(0), 1,
                cv::LINE_8, kShift);
  cv::Mat outside;
  cv::bitwise_not(inside, outside);
  cv::bitwise_or(ink, outside, ink);
}

}  // namespace floorcast::maptools::plan_grid
