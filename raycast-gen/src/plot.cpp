#include "floorcast/raycast/plot.hpp"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <string_view>

#include "floorcast/core/atomic_file.hpp"
#include "floorcast/core/error.hpp"

namespace floorcast::raycast {

void plot_cell(const artifacts::RayTable& table, const artifacts::OccupancyGrid& grid,
               const std::vector<artifacts::PolygonWithHoles>& polygons, const PlotOptions& po,
               const std::filesystem::path& out_png) {
  const artifacts::RayTableMeta& meta = table.meta();
  if (grid.content_sha256() != meta.grid_sha256)
    throw core::StaleArtifactError(core::str_cat(
        table.path().string(), ": was cast from another grid than the one given: rebuild it"));
  if (!meta.geometry.contains(po.cell))
    core::fail("cell (", po.cell.col, ",", po.cell.row, ") is outside the table's ",
               meta.geometry.cols(), " x ", meta.geometry.rows(),
               " cells (--cell X,Y: column, row)");
  if (po.max_side_px < 16 || po.max_side_px > 20000)
    core::fail("picture size ", po.max_side_px, " px is out of range: expected 16..20000");
  if (!table.view().was_cast(meta.geometry.linear(po.cell)))
    core::fail("cell (", po.cell.col, ",", po.cell.row,
               ") was not cast (its centre is not in free space): nothing to draw");
  const core::GridGeometry& src = grid.geometry();
  const core::Vec2 c = meta.geometry.cell_center(po.cell);
  // View: the cell's reach (max range around it), clipped to the grid.
  const core::Vec2 o = src.origin_m();
  const double x0 = std::max(o.x, c.x - meta.max_range_m),
               x1 = std::min(o.x + src.width_m(), c.x + meta.max_range_m);
  const double y0 = std::max(o.y, c.y - meta.max_range_m),
               y1 = std::min(o.y + src.height_m(), c.y + meta.max_range_m);
  const double px_per_m = po.max_side_px / std::max(x1 - x0, y1 - y0);
  const int w = std::max(1, int(std::lround((x1 - x0) * px_per_m)));
  const int h = std::max(1, int(std::lround((y1 - y0) * px_per_m)));
  auto to_px = [&](core::Vec2 p) {
    return cv::Point2d((p.x - x0) * px_per_m, (y1 - p.y) * px_per_m);  // image rows run down
  };
  cv::Mat img(h, w, CV_8UC3);
  for (int py = 0; py < h; ++py)
    for (int px = 0; px < w; ++px) {
      const core::Vec2 p{x0 + (px + 0.5) / px_per_m, y1 - (py + 0.5) / px_per_m};
      const auto cell = src.cell_containing(p);
      const artifacts::Cell v = cell ? grid.at(*cell) : artifacts::Cell::Unknown;
      const unsigned char g =
          v == artifacts::Cell::Free ? 255 : (v == artifacts::Cell::Occupied ? 0 : 160);
      img.at<cv::Vec3b>(py, px) = {g, g, g};
    }
  const int shift = 4;  // sub-pixel drawing
  auto fx = [&](cv::Point2d p) {
    return cv::Point(int(std::lround(p.x * (1 << shift))), int(std::lround(p.y * (1 << shift))));
  };
  for (const auto& poly : polygons) {
    auto ring = [&](const artifacts::Ring& r) {
      for (std::size_t i = 0; i < r.size(); ++i)
        cv::line(img, fx(to_px(r[i])), fx(to_px(r[(i + 1) % r.size()])), {255, 80, 0}, 1,
                 cv::LINE_AA, shift);
    };
    ring(poly.outer);
    for (const auto& hole : poly.holes) ring(hole);
  }
  const std::size_t cell = meta.geometry.linear(po.cell);
  const int arm = std::max(2, po.max_side_px / 200);
  for (int k = 0; k < meta.angles.count(); ++k) {
    const double th = meta.angles.angle(k), r = table.view().range_m(cell, k);
    const cv::Point2d hit = to_px(c + r * core::Vec2{std::cos(th), std::sin(th)});
    cv::line(img, fx(to_px(c)), fx(hit), {60, 60, 230}, 1, cv::LINE_AA, shift);
    cv::drawMarker(img, cv::Point(int(std::lround(hit.x)), int(std::lround(hit.y))), {0, 170, 0},
                   cv::MARKER_CROSS, 2 * arm, 1);
  }
  cv::circle(img, fx(to_px(c)), 3 << shift, {200, 0, 0}, cv::FILLED, cv::LINE_AA, shift);
  // The format the name says (a .jpg holding PNG bytes confuses every viewer), or refused.
  std::string ext = out_png.extension().string();
  for (char& ch : ext) ch = char(std::tolower(static_cast<unsigned char>(ch)));
  if (ext != ".png" && ext != ".jpg" && ext != ".jpeg")
    core::fail(out_png.string(), ": --out must name a .png, .jpg or .jpeg file");
  std::vector<unsigned char> png;
  if (!cv::imencode(ext, img, png)) core::fail(out_png.string(), ": cannot encode the image");
  core::write_file_atomically(
      out_png, std::string_view(reinterpret_cast<const char*>(png.data()), png.size()));
}

}  // namespace floorcast::raycast
