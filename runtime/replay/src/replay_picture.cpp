#include "floorcast/replay/replay_picture.hpp"

#include <algorithm>
#include <cmath>
#include <string>

#include "floorcast/core/error.hpp"
#include "floorcast/picture/text.hpp"

namespace floorcast::replay {
namespace {

namespace pic = floorcast::picture;

// A polyline through the rows' positions, broken where consecutive rows are further apart than
// `max_jump_m` (a global run's estimate jumps between hypotheses before it converges).
void draw_path(pic::MapCanvas& m, const std::vector<logs::TrackRow>& rows, std::size_t from,
               std::size_t to, pic::Rgb colour, double max_jump_m, int thickness) {
  for (std::size_t i = from + 1; i < to; ++i) {
    const core::Vec2 a = rows[i - 1].pose.position(), b = rows[i].pose.position();
    if (std::hypot(b.x - a.x, b.y - a.y) <= max_jump_m)
      m.line(a, b, colour, thickness);
    else
      m.disc(b, 1.5, colour);
  }
}

}  // namespace

pic::Canvas draw_replay(const artifacts::RayTableView& table, const ReplayResult& result,
                        const std::vector<logs::TrackRow>& reference, int max_side) {
  const core::GridGeometry& g = table.geometry();
  const core::Vec2 origin = g.origin_m();
  // At most 4 pixels per cell: a small room is not blown up to max_side.
  const double scale = std::min(pic::MapCanvas::fit_scale({g.width_m(), g.height_m()}, max_side),
                                4.0 / g.resolution_m());
  const int legend = 14;
  const int w = std::max(1, int(std::lround(g.width_m() * scale)));
  const int h = std::max(1, int(std::lround(g.height_m() * scale)));
  pic::Canvas canvas(w, h + legend, pic::kWhite);
  pic::MapCanvas m(canvas, {origin.x, origin.y - legend / scale}, scale);

  // The map: per pixel, the cast mask at the pixel's centre; a pixel off the free space that
  // touches one on it is a wall.
  std::vector<std::uint8_t> free(std::size_t(w) * std::size_t(h));
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x) {
      const double mx = origin.x + (x + 0.5) / scale, my = origin.y + (h - y - 0.5) / scale;
      const std::ptrdiff_t c = table.cell_of(mx, my);
      free[std::size_t(y) * std::size_t(w) + std::size_t(x)] =
          c >= 0 && table.was_cast(std::size_t(c));
    }
  auto is_free = [&](int x, int y) {
    return x >= 0 && y >= 0 && x < w && y < h &&
           free[std::size_t(y) * std::size_t(w) + std::size_t(x)];
  };
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x) {
      if (is_free(x, y)) continue;
      const bool wall =
          is_free(x - 1, y) || is_free(x + 1, y) || is_free(x, y - 1) || is_free(x, y + 1);
      canvas.set(x, y, wall ? kWallColour : kUnknownColour);
    }

  // The clouds first, the tracks over them.
  for (const CloudSnapshot& s : result.snapshots)
    for (const core::Pose2& p : s.poses) {
      const int x = int(m.px(p.x)), y = int(m.py(p.y));
      canvas.set(x, y, kParticleColour);
      canvas.set(x + 1, y, kParticleColour);
    }
  // Logs scan every 0.5 m or so (Intel: 0.7 m median, 1.2 m at most when tracked): a jump of more
  // than 5 m is the estimate changing its mind, not the robot driving.
  const double jump = 5.0;  // m
  if (!reference.empty()) draw_path(m, reference, 0, reference.size(), kReferenceColour, 1e9, 2);
  const auto& track = result.track;
  const std::size_t converged = result.convergence ? result.convergence->row : 0;
  if (converged > 0)
    for (std::size_t i = 0; i < converged; ++i)
      m.disc(track[i].pose.position(), 1.0, kEarlyEstimateColour);
  draw_path(m, track, converged, track.size(), kEstimateColour, jump, 1);
  if (!track.empty()) {
    const logs::TrackRow& start = result.convergence ? track[converged] : track.front();
    m.pose(start.pose.position(), start.pose.theta,
           result.convergence ? kConvergenceColour : pic::kBlack, 10.0);
  }

  // The legend along the bottom.
  int x = 4;
  const int y = h + 4;
  auto key = [&](pic::Rgb c, const std::string& text) {
    canvas.rect(x, y, x + 6, y + 6, c);
    pic::draw_text(canvas, x + 9, y, text, pic::kBlack);
    x += 9 + pic::text_width(text) + 12;
  };
  key(kEstimateColour, "ESTIMATE");
  if (!reference.empty()) key(kReferenceColour, "REFERENCE");
  if (!result.snapshots.empty()) {
    std::string scans;
    for (const CloudSnapshot& s : result.snapshots)
      scans += core::str_cat(scans.empty() ? "" : ",", s.scan);
    key(kParticleColour, "PARTICLES AT SCAN " + scans);
  }
  if (result.convergence)
    key(kConvergenceColour, core::str_cat("CONVERGED AT SCAN ", result.convergence->scan));
  return canvas;
}

}  // namespace floorcast::replay
