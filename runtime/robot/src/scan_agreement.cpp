#include "floorcast/robot/scan_agreement.hpp"

#include <cmath>

namespace floorcast::robot {

namespace {
// Whether the beam from `o` along unit `d`, `length` long (plus the margin), crosses the opening
// (its segment extended by the margin at both ends).
bool crosses(core::Vec2 o, double dx, double dy, double length, const Opening& w, double margin) {
  double ex = w.b.x - w.a.x, ey = w.b.y - w.a.y;
  const double len = std::hypot(ex, ey);
  if (!(len > 0)) return false;
  ex /= len;
  ey /= len;
  const double denom = dx * ey - dy * ex;     // cross(d, e)
  if (std::abs(denom) < 1e-12) return false;  // parallel: it runs along the opening
  const double wx = w.a.x - o.x, wy = w.a.y - o.y;
  const double t = (wx * ey - wy * ex) / denom;  // along the beam
  const double u = (wx * dy - wy * dx) / denom;  // along the opening, from a
  return t >= 0 && t <= length + margin && u >= -margin && u <= len + margin;
}
}  // namespace

double ScanAgreement::through_share() const {
  if (outside > 0 && usable == 0) return 1.0;
  return usable > 0 ? double(through) / double(usable) : 0.0;
}

ScanAgreement scan_agreement(const core::RangeSource& map, const core::Pose2& pose,
                             const mcl::SelectedBeams& beams, const AgreementConfig& config) {
  ScanAgreement a;
  const double c = std::cos(pose.theta), s = std::sin(pose.theta);
  const core::Vec2 origin{pose.x + c * config.mount_x_m - s * config.mount_y_m,
                          pose.y + s * config.mount_x_m + c * config.mount_y_m};
  for (int i = 0; i < beams.count; ++i) {
    const auto k = std::size_t(i);
    if (beams.is_max[k]) continue;
    const double expected = map.range_m(origin, pose.theta + beams.bearing_rad[k]);
    if (expected <= 0.0) {
      ++a.outside;
      continue;
    }
    if (expected >= config.max_range_m) continue;  // open to the map's edge: nothing to compare
    if (!config.openings.empty()) {
      const double heading = pose.theta + beams.bearing_rad[k];
      const double dx = std::cos(heading), dy = std::sin(heading);
      bool beyond = false;
      for (const Opening& o : config.openings)
        beyond = beyond || crosses(origin, dx, dy, expected, o, config.opening_margin_m);
      if (beyond) continue;
    }
    ++a.usable;
    if (beams.range_m[k] > expected + config.tolerance_m + config.tolerance_share * expected)
      ++a.through;
  }
  return a;
}

}  // namespace floorcast::robot
