// Step 2: darkness -> ink. Anti-aliased strokes fade at their edges; a pixel counts as ink from
// ink_threshold of full black on.
#include <cmath>
#include <opencv2/imgproc.hpp>

#include "steps.hpp"

namespace floorcast::maptools::plan_grid {

void threshold_ink(cv::Mat& darkness, double ink_threshold) {
  // THRESH_BINARY keeps values > thresh: > ceil(t * 255) - 1 is >= ceil(t * 255), i.e. >= t.
  // In place: the darkness buffer becomes the ink mask (no second 65 MB image).
  cv::threshold(darkness, darkness, std::ceil(ink_threshold * 255.0) - 1.0, 255, cv::THRESH_BINARY);
}

}  // namespace floorcast::maptools::plan_grid
