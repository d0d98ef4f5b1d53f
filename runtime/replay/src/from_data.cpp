#include "floorcast/replay/from_data.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "floorcast/core/error.hpp"

namespace floorcast::replay {
namespace {

constexpr double kDeg = 3.14159265358979323846 / 180.0;

double median(std::vector<double> v) {
  const auto mid = v.begin() + std::ptrdiff_t(v.size() / 2);
  std::nth_element(v.begin(), mid, v.end());
  return *mid;
}

// v with `decimals` digits after the point.
std::string num(double v, int decimals) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.*f", decimals, v);
  return buf;
}

// (x m, y m, yaw deg) of a mount.
std::string mount_text(double x, double y, double yaw_rad) {
  return core::str_cat("(", num(x, 3), " m, ", num(y, 3), " m, ", num(yaw_rad / kDeg, 2), " deg)");
}

}  // namespace

MountFromLog derive_mount(const logs::Log& log) {
  MountFromLog m;
  std::vector<core::Pose2> offsets;
  for (const auto& s : log.scans)
    if (s.reference && s.odometry) offsets.push_back(s.odometry->between(*s.reference));
  m.scans_with_both = offsets.size();
  if (offsets.empty()) return m;
  std::vector<double> xs, ys, ts;
  for (const auto& o : offsets) {
    xs.push_back(o.x);
    ys.push_back(o.y);
    ts.push_back(o.theta);
  }
  m.offset = {median(xs), median(ys), core::wrap_angle(median(ts))};
  for (const auto& o : offsets) {
    m.spread_position_m =
        std::max(m.spread_position_m, std::hypot(o.x - m.offset.x, o.y - m.offset.y));
    m.spread_heading_rad =
        std::max(m.spread_heading_rad, std::abs(core::angle_diff(o.theta, m.offset.theta)));
  }
  m.rigid = m.spread_position_m <= MountFromLog::kRigidPositionM &&
            m.spread_heading_rad <= MountFromLog::kRigidHeadingRad;
  return m;
}

std::string MountFromLog::describe() const {
  if (scans_with_both == 0) return "the log's scans carry no robot pose beside the laser pose";
  const std::string off = mount_text(offset.x, offset.y, offset.theta);
  constexpr double kSame = 1e-9;  // m and rad: the pose written twice, up to rounding
  if (rigid && spread_position_m < kSame && spread_heading_rad < kSame &&
      std::abs(offset.x) < kSame && std::abs(offset.y) < kSame && std::abs(offset.theta) < kSame)
    return core::str_cat("laser and robot pose are the same on all ", scans_with_both,
                         " scans (the log carries one pose, the laser's): mount 0");
  if (rigid)
    return core::str_cat("laser pose = robot pose + ", off, " on all ", scans_with_both,
                         " scans (within ", num(spread_position_m * 1e3, 1), " mm, ",
                         num(spread_heading_rad / kDeg, 2), " deg", "): one rigid mount");
  return core::str_cat("laser minus robot pose is not one rigid offset over the ", scans_with_both,
                       " scans (median ", off, ", spread up to ", num(spread_position_m, 3), " m, ",
                       num(spread_heading_rad / kDeg, 2), " deg",
                       "; one of them corrected?): no mount derived");
}

std::string mount_contradiction(const MountFromLog& m, const mcl::SensorConfig& c) {
  if (!m.rigid) return {};
  const double dp = std::hypot(c.mount_x_m - m.offset.x, c.mount_y_m - m.offset.y);
  const double dh = std::abs(core::angle_diff(c.mount_yaw_rad, m.offset.theta));
  if (dp <= MountFromLog::kContradictPositionM && dh <= MountFromLog::kContradictHeadingRad)
    return {};
  return core::str_cat(
      "the configured LIDAR mount ", mount_text(c.mount_x_m, c.mount_y_m, c.mount_yaw_rad),
      " contradicts the log's ", mount_text(m.offset.x, m.offset.y, m.offset.theta), " by ",
      num(dp * 100, 1), " cm and ", num(dh / kDeg, 2), " deg (limits 2 cm, 1 deg)");
}

BeamLayout beam_layout(const logs::Log& log) {
  BeamLayout b;
  b.scans = log.scans.size();
  if (log.scans.empty()) return b;
  const auto& f = log.scans.front();
  b.min_readings = b.max_readings = f.ranges.size();
  b.angle_min_rad = f.angle_min_rad;
  b.angle_increment_rad = f.angle_increment_rad;
  for (const auto& s : log.scans) {
    b.min_readings = std::min(b.min_readings, s.ranges.size());
    b.max_readings = std::max(b.max_readings, s.ranges.size());
    if (s.ranges.size() != f.ranges.size() || std::abs(s.angle_min_rad - f.angle_min_rad) > 1e-9 ||
        std::abs(s.angle_increment_rad - f.angle_increment_rad) > 1e-12)
      b.uniform = false;
  }
  return b;
}

std::string BeamLayout::describe() const {
  if (scans == 0) return "no scans";
  const double last =
      angle_min_rad + double(max_readings ? max_readings - 1 : 0) * angle_increment_rad;
  if (!uniform)
    return core::str_cat(scans, " scans of ", min_readings, " .. ", max_readings,
                         " readings, layouts differ (each scan's own bearings are used)");
  return core::str_cat(scans, " scans of ", max_readings, " readings, ",
                       num(angle_min_rad / kDeg, 2), " .. ", num(last / kDeg, 2), " deg every ",
                       num(angle_increment_rad / kDeg, 3), " deg");
}

Agreement scan_agreement(const logs::Log& log, std::size_t first_scan,
                         const std::vector<logs::TrackRow>& track,
                         const artifacts::RayTableView& table, const mcl::SensorConfig& sensor,
                         std::size_t window_scans, double tolerance_m) {
  Agreement a;
  const core::Pose2 mount{sensor.mount_x_m, sensor.mount_y_m, sensor.mount_yaw_rad};
  const double max_range = std::min(
      sensor.max_range_m > 0 ? sensor.max_range_m : table.max_range_m(), table.max_range_m());
  for (std::size_t i = 0; i < track.size() && i < window_scans; ++i) {
    if (first_scan + i >= log.scans.size()) break;
    const auto& s = log.scans[first_scan + i];
    const core::Pose2 laser = track[i].pose.compose(mount);
    ++a.scans;
    const std::ptrdiff_t cell = table.cell_of(laser.position());
    const bool inside = cell >= 0 && table.was_cast(std::size_t(cell));
    for (std::size_t k = 0; k < s.ranges.size(); ++k) {
      const double r = double(s.ranges[k]);
      if (!(r > sensor.min_range_m) || !(r < max_range)) continue;  // no-returns, NaN: not counted
      ++a.readings;
      if (!inside) continue;  // a pose off the free space agrees with nothing
      const int bin =
          table.nearest_bin(laser.theta + s.angle_min_rad + double(k) * s.angle_increment_rad);
      if (std::abs(table.range_m(std::size_t(cell), bin) - r) <= tolerance_m) ++a.agreeing;
    }
  }
  return a;
}

std::string agreement_warning(const Agreement& a) {
  if (a.readings == 0 || a.share() >= Agreement::kWarnBelow) return {};
  return core::str_cat("warning: over the first ", a.scans, " scans only ",
                       num(100.0 * a.share(), 0), " % of ", a.readings,
                       " readings agree with the table (within ", num(Agreement::kToleranceM, 2),
                       " m at the estimated pose; ", num(100.0 * Agreement::kWarnBelow, 0),
                       " % expected): is this log from the table's building?");
}

}  // namespace floorcast::replay
