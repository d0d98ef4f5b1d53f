// Step 7b: a leak's report, the narrowest opening it passes.
#include <algorithm>
#include <opencv2/imgproc.hpp>

#include "floorcast/core/union_find.hpp"
#include "pooling.hpp"
#include "steps.hpp"

namespace floorcast::maptools::plan_grid {
namespace {

cv::Point find_edge_pixel(const cv::Mat& m, std::uint8_t value) {
  for (int c = 0; c < m.cols; ++c) {
    if (m.at<std::uint8_t>(0, c) == value) return {c, 0};
    if (m.at<std::uint8_t>(m.rows - 1, c) == value) return {c, m.rows - 1};
  }
  for (int r = 0; r < m.rows; ++r) {
    if (m.at<std::uint8_t>(r, 0) == value) return {0, r};
    if (m.at<std::uint8_t>(r, m.cols - 1) == value) return {m.cols - 1, r};
  }
  return {0, 0};
}

}  // namespace

// The narrowest opening on the widest path from the seeds to the drawing's edge (a maximin
// path: the bottleneck any leak must pass). Computed on a pooled copy of the walls (blocks of
// f x f pixels, about 2 cm): clear blocks are activated in order of decreasing distance to the
// walls, joined with active neighbours, until a seed's set meets the edge's set; the block that
// joins them is the bottleneck and twice its clearance the opening's width.
Leak find_leak(const cv::Mat& fill, const Frame& fr, const std::vector<cv::Point>& seed_px,
               int gap_radius_px) {
  const int f = pool_factor(fr);
  cv::Mat coarse_clear =
      pool_any(fill, f, [](std::uint8_t v) { return v == kWall || v == kClosed; });
  cv::bitwise_not(coarse_clear, coarse_clear);
  const int cw = coarse_clear.cols, ch = coarse_clear.rows;
  cv::Mat dist;
  cv::distanceTransform(coarse_clear, dist, cv::DIST_L2, cv::DIST_MASK_5);
  const std::size_t n = std::size_t(cw) * std::size_t(ch);
  std::vector<int> order;
  order.reserve(n);
  for (std::size_t i = 0; i < n; ++i)
    if (coarse_clear.data[i]) order.push_back(int(i));
  const float* d = dist.ptr<float>(0);
  std::sort(order.begin(), order.end(), [d](int a, int b) { return d[a] > d[b]; });
  core::UnionFind sets(int(n) + 1);
  sets.reset(int(n) + 1);
  const int edge = int(n);
  std::vector<char> active(n, 0);
  std::vector<int> seeds;
  for (const cv::Point& s : seed_px) seeds.push_back((s.y / f) * cw + s.x / f);
  const cv::Point e = find_edge_pixel(fill, kFlood);
  Leak leak{};
  leak.edge_m = fr.pixel_centre(e.x, e.y);
  for (int i : order) {
    active[std::size_t(i)] = 1;
    const int r = i / cw, c = i % cw;
    if (r == 0 || c == 0 || r == ch - 1 || c == cw - 1) sets.unite(i, edge);
    if (c > 0 && active[std::size_t(i - 1)]) sets.unite(i, i - 1);
    if (c < cw - 1 && active[std::size_t(i + 1)]) sets.unite(i, i + 1);
    if (r > 0 && active[std::size_t(i - cw)]) sets.unite(i, i - cw);
    if (r < ch - 1 && active[std::size_t(i + cw)]) sets.unite(i, i + cw);
    const int root = sets.find(edge);
    for (int s : seeds)
      if (active[std::size_t(s)] && sets.find(s) == root) {
        leak.location_m = fr.to_map((c + 0.5) * f, (r + 0.5) * f);
        // Clearance to the nearest wall block centre, both sides, plus the gap dilation that
        // the wall mask added to the ink.
        leak.width_m = (2.0 * double(d[i]) * f + 2.0 * gap_radius_px) * fr.p;
        return leak;
      }
  }
  // The pooled walls seal the opening: it is narrower than one pooled block.
  leak.location_m = fr.to_map(seed_px[0].x + 0.5, seed_px[0].y + 0.5);
  leak.width_m = (f + 2.0 * gap_radius_px) * fr.p;
  return leak;
}

}  // namespace floorcast::maptools::plan_grid
