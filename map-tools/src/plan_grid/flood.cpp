// Step 7: free space flooded from the seeds (or the largest enclosed region).
#include <opencv2/imgproc.hpp>

#include "floorcast/core/error.hpp"
#include "steps.hpp"

namespace floorcast::maptools::plan_grid {

cv::Rect flood_from_seeds(cv::Mat& fill, const std::vector<cv::Point>& seeds) {
  cv::Rect flood_box;
  for (const cv::Point& s : seeds) {
    if (fill.at<std::uint8_t>(s) == kFlood) continue;
    cv::Rect box;
    cv::floodFill(fill, s, kFlood, &box, 0, 0, 4);
    flood_box = flood_box.area() ? (flood_box | box) : box;
  }
  return flood_box;
}

cv::Point largest_enclosed_region(const cv::Mat& fill, const Frame& fr, const std::string& name) {
  // Label the clear pixels once (4-connected, as the flood), keep the largest component whose
  // bounding box stays off the drawing's edge (a component touches the edge exactly when its
  // box does), and return a pixel of its top row.
  cv::Mat clear, labels, stats, centroids;
  cv::compare(fill, 0, clear, cv::CMP_EQ);
  const int n = cv::connectedComponentsWithStats(clear, labels, stats, centroids, 4, CV_32S);
  clear.release();
  int best_area = 0, best_label = -1;
  for (int l = 1; l < n; ++l) {
    const cv::Rect box(stats.at<int>(l, cv::CC_STAT_LEFT), stats.at<int>(l, cv::CC_STAT_TOP),
                       stats.at<int>(l, cv::CC_STAT_WIDTH), stats.at<int>(l, cv::CC_STAT_HEIGHT));
    if (fr.touches_edge(box)) continue;
    if (stats.at<int>(l, cv::CC_STAT_AREA) > best_area)
      best_area = stats.at<int>(l, cv::CC_STAT_AREA), best_label = l;
  }
  if (best_label > 0) {
    const int y = stats.at<int>(best_label, cv::CC_STAT_TOP);
    const int* row = labels.ptr<int>(y);
    for (int c = stats.at<int>(best_label, cv::CC_STAT_LEFT); c < fr.w; ++c)
      if (row[c] == best_label) return {c, y};
  }
  core::fail(name,
             ": no enclosed region: every clear pixel is connected to the drawing's edge; give "
             "seed points and close the outline (--boundary)");
}

}  // namespace floorcast::maptools::plan_grid
