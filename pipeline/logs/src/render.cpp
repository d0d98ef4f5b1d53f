#include "floorcast/logs/render.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include "floorcast/core/error.hpp"

namespace floorcast::logs {
namespace {

constexpr std::size_t kMaxRenderCells = std::size_t{1} << 27;  // 134 M cells: 1 GiB of counters

template <class F>
void for_each_beam(const Log& log, const RenderOptions& o, F&& f) {
  for (const ScanRecord& s : log.scans) {
    if (!s.reference) continue;
    const core::Pose2 laser = s.reference->compose(o.mount);
    for (std::size_t i = 0; i < s.ranges.size(); ++i) {
      const double r = double(s.ranges[i]);
      if (!(r > 0) || r >= o.max_range_m || !std::isfinite(r)) continue;  // no return
      const double th = laser.theta + s.angle_min_rad + double(i) * s.angle_increment_rad;
      f(laser.position(), core::Vec2{laser.x + r * std::cos(th), laser.y + r * std::sin(th)});
    }
  }
}

}  // namespace

RenderedGrid render_scans(const Log& log, const RenderOptions& o) {
  if (!(o.resolution_m > 0) || !std::isfinite(o.resolution_m))
    core::fail("from-log: resolution ", o.resolution_m, " must be > 0");
  if (!(o.occupied_ratio > 0 && o.occupied_ratio <= 1))
    core::fail("from-log: occupied ratio ", o.occupied_ratio, " must be in (0, 1]");
  if (!(o.margin_m >= 0)) core::fail("from-log: margin ", o.margin_m, " must be >= 0");
  double x0 = std::numeric_limits<double>::infinity(), y0 = x0, x1 = -x0, y1 = -x0;
  std::size_t scans = 0;
  for (const ScanRecord& s : log.scans)
    if (s.reference) {
      ++scans;
      const core::Pose2 laser = s.reference->compose(o.mount);
      x0 = std::min(x0, laser.x), x1 = std::max(x1, laser.x);
      y0 = std::min(y0, laser.y), y1 = std::max(y1, laser.y);
    }
  if (scans == 0) core::fail("from-log: no scan has a reference pose");
  for_each_beam(log, o, [&](core::Vec2, core::Vec2 e) {
    x0 = std::min(x0, e.x), x1 = std::max(x1, e.x);
    y0 = std::min(y0, e.y), y1 = std::max(y1, e.y);
  });
  const double res = o.resolution_m;
  const core::Vec2 origin{std::floor((x0 - o.margin_m) / res) * res,
                          std::floor((y0 - o.margin_m) / res) * res};
  const double cols_d = std::ceil((x1 + o.margin_m - origin.x) / res);
  const double rows_d = std::ceil((y1 + o.margin_m - origin.y) / res);
  if (cols_d * rows_d > double(kMaxRenderCells))
    core::fail("from-log: the scans span ", x1 - x0, " x ", y1 - y0, " m: ", cols_d, " x ", rows_d,
               " cells at ", res, " m is more than ", kMaxRenderCells,
               " cells (use a coarser resolution)");
  RenderedGrid out;
  out.geometry = core::GridGeometry(int(rows_d), int(cols_d), res, origin);
  const core::GridGeometry& g = out.geometry;
  std::vector<std::uint32_t> hits(g.cell_count(), 0), passes(g.cell_count(), 0);
  std::size_t beams = 0;
  for_each_beam(log, o, [&](core::Vec2 a, core::Vec2 b) {
    ++beams;
    // Amanatides & Woo traversal from a to b: every cell before b's is crossed.
    const core::CellIndex end = g.cell_of(b);
    core::CellIndex c = g.cell_of(a);
    const double dx = b.x - a.x, dy = b.y - a.y;
    const int sx = dx > 0 ? 1 : -1, sy = dy > 0 ? 1 : -1;
    const double inf = std::numeric_limits<double>::infinity();
    const core::Vec2 ll = g.cell_lower_left(c);
    double tmx = dx != 0 ? ((dx > 0 ? ll.x + res - a.x : a.x - ll.x) / std::abs(dx)) : inf;
    double tmy = dy != 0 ? ((dy > 0 ? ll.y + res - a.y : a.y - ll.y) / std::abs(dy)) : inf;
    const double tdx = dx != 0 ? res / std::abs(dx) : inf, tdy = dy != 0 ? res / std::abs(dy) : inf;
    const int max_steps = std::abs(end.col - c.col) + std::abs(end.row - c.row);
    for (int step = 0; step < max_steps && !(c == end); ++step) {
      if (g.contains(c)) ++passes[g.linear(c)];
      if (tmx < tmy) {
        c.col += sx;
        tmx += tdx;
      } else {
        c.row += sy;
        tmy += tdy;
      }
    }
    if (g.contains(end)) ++hits[g.linear(end)];
  });
  out.cells.assign(g.cell_count(), std::uint8_t(artifacts::Cell::Unknown));
  for (std::size_t i = 0; i < out.cells.size(); ++i) {
    const double h = hits[i], p = passes[i];
    if (h > 0 && h >= o.occupied_ratio * (h + p))
      out.cells[i] = std::uint8_t(artifacts::Cell::Occupied);
    else if (p > 0 || h > 0)
      out.cells[i] = std::uint8_t(artifacts::Cell::Free);
  }
  out.scans_used = scans;
  out.beams_used = beams;
  return out;
}

}  // namespace floorcast::logs
