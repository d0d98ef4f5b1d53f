// Step 7: free space flooded from the seeds (or the largest enclosed region).
#include <algorithm>
#include <opencv2/imgproc.hpp>

#include "steps.hpp"

namespace floorcast::maptools::plan_grid {

namespace {

// A value the fill mask never holds otherwise: the pixels of the flood being measured.
constexpr std::uint8_t kMarking = 64;

// Floods kFlood from `s`; with a log, through kMarking, so that one pass over the flood's box
// measures exactly this flood's pixels (other regions may lie inside its box).
cv::Rect flood_one(cv::Mat& fill, cv::Point s, FloodLog* log) {
  cv::Rect box;
  if (!log) {
    cv::floodFill(fill, s, kFlood, &box, 0, 0, 4);
    return box;
  }
  cv::floodFill(fill, s, kMarking, &box, 0, 0, 4);
  FloodRecord rec;
  for (int r = box.y; r < box.y + box.height; ++r) {
    std::uint8_t* px = fill.ptr<std::uint8_t>(r);
    long long n = 0, sx = 0;
    for (int c = box.x; c < box.x + box.width; ++c)
      if (px[c] == kMarking) {
        px[c] = kFlood;
        ++n;
        sx += c;
        if (rec.first.x < 0) rec.first = {c, r};
      }
    rec.area += n;
    rec.sum_x += sx;
    rec.sum_y += n * r;
  }
  log->push_back(rec);
  return box;
}

}  // namespace

cv::Rect flood_from_seeds(cv::Mat& fill, const std::vector<cv::Point>& seeds, FloodLog* log) {
  cv::Rect flood_box;
  for (const cv::Point& s : seeds) {
    if (fill.at<std::uint8_t>(s) == kFlood) continue;
    const cv::Rect box = flood_one(fill, s, log);
    flood_box = flood_box.area() ? (flood_box | box) : box;
  }
  return flood_box;
}

int flood_enclosed_regions(cv::Mat& fill, const Frame& fr, double radius_m, FloodLog* log) {
  // The distance of each clear pixel to the nearest non-clear one: a region holds the disc when
  // its largest distance reaches the radius (wall interiors between double lines do not).
  cv::Mat clear, labels, stats, centroids, dist;
  cv::compare(fill, 0, clear, cv::CMP_EQ);
  const int n = cv::connectedComponentsWithStats(clear, labels, stats, centroids, 4, CV_32S);
  if (n <= 1) return 0;
  cv::distanceTransform(clear, dist, cv::DIST_L2, cv::DIST_MASK_3);
  clear.release();
  std::vector<float> reach(std::size_t(n), 0.f);
  std::vector<cv::Point> at(std::size_t(n), {-1, -1});
  for (int r = 0; r < fill.rows; ++r) {
    const int* l = labels.ptr<int>(r);
    const float* d = dist.ptr<float>(r);
    for (int c = 0; c < fill.cols; ++c)
      if (l[c] > 0 && d[c] > reach[std::size_t(l[c])]) {
        reach[std::size_t(l[c])] = d[c];
        at[std::size_t(l[c])] = {c, r};
      }
  }
  // A room also holds more than the robot standing still: at least the area of a disc of twice
  // the radius (0.36 m^2 for the Roomba), so the outlines of pillars and columns (a 0.5 m square
  // pillar encloses 0.23 m^2 between its strokes) stay obstacles.
  const double r_px = radius_m / fr.p;
  const float need = float(r_px);
  const double min_px = 4.0 * 3.14159265358979 * r_px * r_px;
  int added = 0;
  for (int k = 1; k < n; ++k) {
    const cv::Rect box(stats.at<int>(k, cv::CC_STAT_LEFT), stats.at<int>(k, cv::CC_STAT_TOP),
                       stats.at<int>(k, cv::CC_STAT_WIDTH), stats.at<int>(k, cv::CC_STAT_HEIGHT));
    if (fr.touches_edge(box) || reach[std::size_t(k)] < need ||
        stats.at<int>(k, cv::CC_STAT_AREA) < min_px)
      continue;
    flood_one(fill, at[std::size_t(k)], log);
    ++added;
  }
  return added;
}

std::vector<FreeRegion> flooded_regions(const cv::Mat& fill, const Frame& fr) {
  cv::Mat flooded, labels, stats, centroids;
  cv::compare(fill, kFlood, flooded, cv::CMP_EQ);
  const int n = cv::connectedComponentsWithStats(flooded, labels, stats, centroids, 4, CV_32S);
  std::vector<FreeRegion> out;
  int largest = 0;
  for (int k = 1; k < n; ++k)
    if (largest == 0 ||
        stats.at<int>(k, cv::CC_STAT_AREA) > stats.at<int>(largest, cv::CC_STAT_AREA))
      largest = k;
  for (int k = 1; k < n; ++k) {
    if (k == largest) continue;
    out.push_back({fr.to_map(centroids.at<double>(k, 0) + 0.5, centroids.at<double>(k, 1) + 0.5),
                   stats.at<int>(k, cv::CC_STAT_AREA) * fr.p * fr.p});
  }
  std::sort(out.begin(), out.end(),
            [](const FreeRegion& a, const FreeRegion& b) { return a.area_m2 > b.area_m2; });
  return out;
}

std::vector<FreeRegion> flooded_regions(const FloodLog& log, const Frame& fr) {
  // The floods in the labelling's order (by first pixel in raster order), then the same choice of
  // the largest and the same sort as above, so that the report is the same, ties included. The
  // centroid is the labelling's: the coordinate sums (exact integers) over the area.
  FloodLog floods = log;
  std::sort(floods.begin(), floods.end(), [](const FloodRecord& a, const FloodRecord& b) {
    return a.first.y != b.first.y ? a.first.y < b.first.y : a.first.x < b.first.x;
  });
  std::size_t largest = 0;
  for (std::size_t k = 1; k < floods.size(); ++k)
    if (floods[k].area > floods[largest].area) largest = k;
  std::vector<FreeRegion> out;
  for (std::size_t k = 0; k < floods.size(); ++k) {
    if (k == largest) continue;
    const int area = int(floods[k].area);
    const double cx = double(floods[k].sum_x) / area, cy = double(floods[k].sum_y) / area;
    out.push_back({fr.to_map(cx + 0.5, cy + 0.5), area * fr.p * fr.p});
  }
  std::sort(out.begin(), out.end(),
            [](const FreeRegion& a, const FreeRegion& b) { return a.area_m2 > b.area_m2; });
  return out;
}

std::optional<cv::Point> largest_enclosed_region(const cv::Mat& fill, const Frame& fr) {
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
      if (row[c] == best_label) return cv::Point{c, y};
  }
  return std::nullopt;
}

std::vector<FreeRegion> clear_regions(const cv::Mat& fill, const Frame& fr, std::size_t max) {
  cv::Mat clear, labels, stats, centroids;
  cv::compare(fill, 0, clear, cv::CMP_EQ);
  const int n = cv::connectedComponentsWithStats(clear, labels, stats, centroids, 4, CV_32S);
  std::vector<FreeRegion> out;
  for (int k = 1; k < n; ++k)
    out.push_back({fr.to_map(centroids.at<double>(k, 0) + 0.5, centroids.at<double>(k, 1) + 0.5),
                   stats.at<int>(k, cv::CC_STAT_AREA) * fr.p * fr.p});
  std::sort(out.begin(), out.end(),
            [](const FreeRegion& a, const FreeRegion& b) { return a.area_m2 > b.area_m2; });
  if (out.size() > max) out.resize(max);
  return out;
}

}  // namespace floorcast::maptools::plan_grid
