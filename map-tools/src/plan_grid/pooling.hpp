#pragma once
// Internal: block pooling, the one helper behind every coarse copy build_plan_grid makes (speck
// labelling, leak analysis, opening closure): 255 where a k x k block holds a pixel for which
// `hit` is true, else 0. Blocks at the right and bottom edges may be partial. A template so the
// predicate inlines: speck removal pools the full print (65 M pixels).
#include <algorithm>
#include <cstdint>
#include <opencv2/core.hpp>

namespace floorcast::maptools::plan_grid {

template <class Hit>
cv::Mat pool_any(const cv::Mat& m, int k, Hit hit) {
  CV_Assert(m.type() == CV_8UC1 && k >= 1);
  cv::Mat pooled((m.rows + k - 1) / k, (m.cols + k - 1) / k, CV_8UC1, cv::Scalar(0));
  for (int r = 0; r < m.rows; ++r) {
    const std::uint8_t* px = m.ptr<std::uint8_t>(r);
    std::uint8_t* out = pooled.ptr<std::uint8_t>(r / k);
    for (int c0 = 0, b = 0; c0 < m.cols; c0 += k, ++b) {
      bool any = false;
      for (int c = c0, e = std::min(m.cols, c0 + k); c < e; ++c) any |= hit(px[c]);
      if (any) out[b] = 255;
    }
  }
  return pooled;
}

}  // namespace floorcast::maptools::plan_grid
