// Step 3: speck removal.
#include <algorithm>
#include <opencv2/imgproc.hpp>

#include "pooling.hpp"
#include "steps.hpp"

namespace floorcast::maptools::plan_grid {

// Labelling a full print (65 M pixels) is the slowest step, so components are labelled on a copy
// pooled by k = speck_px (any ink in a k x k block): 8-connected ink stays connected when pooled,
// so each fine component lies inside one pooled one. A pooled component of at most 2 x 2 blocks
// is a candidate; its fine ink is measured exactly and removed when smaller than speck_px. (Ink
// within k pixels of other ink pools together with it and stays: a speck touching a wall is
// harmless.)
long remove_specks(cv::Mat& ink, int speck_px) {
  if (speck_px <= 1) return 0;
  const int k = speck_px;
  const cv::Mat pooled = pool_any(ink, k, [](std::uint8_t v) { return v != 0; });
  cv::Mat labels, stats, centroids;
  const int n = cv::connectedComponentsWithStats(pooled, labels, stats, centroids, 8, CV_32S);
  long removed = 0;
  for (int l = 1; l < n; ++l) {
    const int x = stats.at<int>(l, cv::CC_STAT_LEFT), y = stats.at<int>(l, cv::CC_STAT_TOP);
    const int w = stats.at<int>(l, cv::CC_STAT_WIDTH), h = stats.at<int>(l, cv::CC_STAT_HEIGHT);
    if (w > 2 || h > 2) continue;
    // Exact fine extent of the ink in this component's blocks.
    int x0 = ink.cols, y0 = ink.rows, x1 = -1, y1 = -1;
    for (int r = y * k; r < std::min(ink.rows, (y + h) * k); ++r) {
      const std::uint8_t* px = ink.ptr<std::uint8_t>(r);
      const int* lab = labels.ptr<int>(r / k);
      for (int c = x * k; c < std::min(ink.cols, (x + w) * k); ++c)
        if (px[c] && lab[c / k] == l)
          x0 = std::min(x0, c), x1 = std::max(x1, c), y0 = std::min(y0, r), y1 = std::max(y1, r);
    }
    if (x1 < 0 || std::max(x1 - x0 + 1, y1 - y0 + 1) >= speck_px) continue;
    ++removed;
    for (int r = y0; r <= y1; ++r) {
      std::uint8_t* px = ink.ptr<std::uint8_t>(r);
      const int* lab = labels.ptr<int>(r / k);
      for (int c = x0; c <= x1; ++c)
        if (lab[c / k] == l) px[c] = 0;
    }
  }
  return removed;
}

}  // namespace floorcast::maptools::plan_grid
