// preview.png of a grid (and of a leaking flood).
#include <algorithm>
#include <cstdio>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "floorcast/core/error.hpp"
#include "floorcast/maptools/plan_grid.hpp"

namespace floorcast::maptools {

std::string render_grid_preview(const artifacts::OccupancyGrid& grid,
                                const std::vector<core::Vec2>& seeds,
                                const std::optional<Leak>& leak,
                                const std::vector<ClosedOpening>& closed,
                                const std::vector<FreeRegion>& candidates) {
  const core::GridGeometry& g = grid.geometry();
  const int longest = std::max(g.rows(), g.cols());
  const int s = std::clamp(800 / std::max(1, longest), 1, 16);  // small grids are magnified
  cv::Mat img(g.rows(), g.cols(), CV_8UC3);
  for (int r = 0; r < g.rows(); ++r) {
    cv::Vec3b* out = img.ptr<cv::Vec3b>(g.rows() - 1 - r);
    for (int c = 0; c < g.cols(); ++c) {
      const artifacts::Cell v = grid.at({r, c});
      out[c] = v == artifacts::Cell::Free       ? cv::Vec3b(255, 255, 255)
               : v == artifacts::Cell::Occupied ? cv::Vec3b(60, 60, 60)
                                                : cv::Vec3b(170, 150, 150);
    }
  }
  if (s > 1) cv::resize(img, img, {}, s, s, cv::INTER_NEAREST);
  auto to_px = [&](core::Vec2 m) {
    return cv::Point(int((m.x - g.origin_m().x) / g.resolution_m() * s),
                     int((g.height_m() - (m.y - g.origin_m().y)) / g.resolution_m() * s));
  };
  const int mark = std::max(3, longest * s / 150);
  for (const core::Vec2& seed : seeds) cv::circle(img, to_px(seed), mark, {0, 170, 0}, cv::FILLED);
  if (leak) {
    const int radius = std::max(mark * 2, int(leak->width_m / g.resolution_m() * s / 2));
    cv::circle(img, to_px(leak->location_m), radius, {0, 0, 255}, std::max(2, mark / 2));
    cv::line(img, to_px(leak->location_m), to_px(leak->edge_m), {0, 0, 255}, std::max(1, mark / 3));
  }
  for (const ClosedOpening& o : closed)
    cv::circle(img, to_px(o.centre_m),
               std::max(mark * 2, int(o.width_m / g.resolution_m() * s / 2)), {200, 0, 200},
               std::max(2, mark / 2));
  for (const FreeRegion& c : candidates) {
    const cv::Point p = to_px(c.centre_m);
    cv::circle(img, p, mark, {0, 140, 255}, cv::FILLED);
    char label[48];
    std::snprintf(label, sizeof label, "%.1f m2 (%.1f, %.1f)", c.area_m2, c.centre_m.x,
                  c.centre_m.y);
    cv::putText(img, label, {p.x + mark + 2, p.y + mark / 2}, cv::FONT_HERSHEY_SIMPLEX, 0.45,
                {0, 100, 220}, 1, cv::LINE_AA);
  }
  std::vector<std::uint8_t> buf;
  if (!cv::imencode(".png", img, buf)) core::fail("preview: PNG encoding failed");
  return std::string(buf.begin(), buf.end());
}

}  // namespace floorcast::maptools
