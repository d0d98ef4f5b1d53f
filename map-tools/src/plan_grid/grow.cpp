// Step 8: rooms keep their drawn size.
#include <opencv2/imgproc.hpp>

#include "steps.hpp"

namespace floorcast::maptools::plan_grid {

cv::Mat grow_flood(cv::Mat& fill, const cv::Mat& ink, int radius_px) {
  // Grow the flood back by r pixel steps (8-neighbour, geodesic: never across ink), so rooms
  // keep their drawn size up to the ink, corners included, while a sealed gap stays sealed:
  // the growth reaches at most r steps into it, and the outside stays outside.
  // (In place, one scratch buffer: fresh 65 MB images cost more in page faults than the passes.)
  cv::Mat free = fill;
  cv::compare(fill, kFlood, free, cv::CMP_EQ);
  cv::Mat grown(free.size(), CV_8UC1);
  for (int k = 0; k < radius_px; ++k) {
    cv::dilate(free, grown, cv::Mat());
    grown.setTo(0, ink);
    std::swap(free, grown);
  }
  return free;
}

}  // namespace floorcast::maptools::plan_grid
