// Step 6: closing breaks in the polylines, and the seeds placed on the result.
#include <cmath>
#include <opencv2/imgproc.hpp>

#include "floorcast/core/error.hpp"
#include "steps.hpp"

namespace floorcast::maptools::plan_grid {

int gap_radius_px(double gap_close_m, double pixel_size_m) {
  return int(std::ceil(gap_close_m / pixel_size_m / 2.0 - 1e-9));
}

cv::Mat close_gaps(const cv::Mat& ink, int radius_px) {
  // A gap of up to 2r pixels between ink ends is sealed in the dilated mask.
  if (radius_px <= 0) return ink.clone();
  cv::Mat fill;
  const int d = 2 * radius_px + 1;
  cv::dilate(ink, fill, cv::getStructuringElement(cv::MORPH_ELLIPSE, {d, d}));
  return fill;
}

std::vector<cv::Point> place_seeds(const std::vector<core::Vec2>& seeds, const cv::Mat& ink,
                                   const cv::Mat& fill, const Frame& fr, int radius_px,
                                   const cv::Point& crop_offset, double gap_close_m,
                                   const std::string& name) {
  std::vector<cv::Point> seed_px;
  for (const core::Vec2& s : seeds) {
    const cv::Point2d q = fr.to_image(s);
    const int col = int(std::floor(q.x)), row = int(std::floor(q.y));
    if (col < 0 || row < 0 || col >= fr.w || row >= fr.h) {
      const core::Vec2 lo = fr.to_map(0, fr.h), hi = fr.to_map(fr.w, 0);
      core::fail(name, ": seed (", s.x, ", ", s.y, ") m lies outside the drawing, which spans [",
                 lo.x, ", ", hi.x, "] x [", lo.y, ", ", hi.y, "] m");
    }
    if (ink.at<std::uint8_t>(row, col))
      core::fail(name, ": seed (", s.x, ", ", s.y, ") m is inside a wall (pixel column ",
                 col + crop_offset.x, ", row ", row + crop_offset.y, " of the print)");
    cv::Point best(-1, -1);
    double best_d = 1e300;
    const int reach = 2 * radius_px + 2;
    for (int dy = -reach; dy <= reach; ++dy)
      for (int dx = -reach; dx <= reach; ++dx) {
        const int x = col + dx, y = row + dy;
        if (x < 0 || y < 0 || x >= fr.w || y >= fr.h || fill.at<std::uint8_t>(y, x) == kWall)
          continue;
        const double dd = dx * dx + dy * dy;
        if (dd < best_d) best_d = dd, best = {x, y};
      }
    if (best.x < 0)
      core::fail(name, ": seed (", s.x, ", ", s.y, ") m is closer than ", gap_close_m,
                 " m to walls on every side");
    seed_px.push_back(best);
  }
  return seed_px;
}

}  // namespace floorcast::maptools::plan_grid
