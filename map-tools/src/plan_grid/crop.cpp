// Step 4: the window kept. Its lower-left corner is origin_m in the map frame.
#include <opencv2/imgproc.hpp>

#include "floorcast/core/error.hpp"
#include "steps.hpp"

namespace floorcast::maptools::plan_grid {

cv::Rect drawing_window(const cv::Mat& ink, bool crop, const std::string& name,
                        double ink_threshold, long specks_removed) {
  if (!crop) return {0, 0, ink.cols, ink.rows};
  const cv::Rect box = cv::boundingRect(ink);
  if (box.area() == 0)
    core::fail(name, ": no drawing found: no pixel is darker than the ink threshold ",
               ink_threshold, " (after removing ", specks_removed, " specks)");
  return box;
}

}  // namespace floorcast::maptools::plan_grid
