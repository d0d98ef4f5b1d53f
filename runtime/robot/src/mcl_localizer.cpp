#include "floorcast/robot/mcl_localizer.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>

#include "floorcast/core/error.hpp"

namespace floorcast::robot {

namespace {
int checked_bins(int bins) {
  if (bins < 1) core::fail("localizer: ", bins, " scan bins, expected at least 1");
  return bins;
}
}  // namespace

MclLocalizer::MclLocalizer(const mcl::MclConfig& config, const artifacts::RayTableView& table,
                           int bins)
    : filter_(config, table),
      bin_rad_(2 * std::numbers::pi / double(checked_bins(bins))),
      binned_(std::size_t(bins)),
      offset_(std::size_t(bins)) {}

mcl::ScanView MclLocalizer::view_of(const io::Scan& scan) {
  if (scan.uniform)
    return {scan.uniform->angle_min_rad, scan.uniform->angle_increment_rad, scan.range_m};
  const int bins = int(binned_.size());
  std::fill(binned_.begin(), binned_.end(), 0.0f);
  std::fill(offset_.begin(), offset_.end(), 0.0f);
  for (std::size_t i = 0; i < scan.size(); ++i) {
    const float r = scan.range_m[i];
    if (!(r > 0) || !std::isfinite(r)) continue;  // no return: the bin stays 0 unless filled
    const double b = double(scan.bearing_rad[i]);
    const double at = b / bin_rad_;
    const double k_near = std::round(at);
    const float off = float(std::abs(at - k_near) * bin_rad_);
    int k = int(std::fmod(k_near, double(bins)));
    if (k < 0) k += bins;
    const auto u = std::size_t(k);
    if (binned_[u] == 0.0f || off < offset_[u]) {
      binned_[u] = r;
      offset_[u] = off;
    }
  }
  return {0.0, bin_rad_, binned_};
}

Estimate MclLocalizer::update(const core::Pose2& odometry, const io::Scan& scan) {
  filter_.update(odometry, view_of(scan));
  const mcl::Estimate& e = filter_.estimate();
  Estimate out;
  out.stamp = scan.stamp;
  out.pose = e.pose;
  out.covariance = e.covariance;
  out.lost = e.lost;
  out.updated = e.updated;
  return out;
}

}  // namespace floorcast::robot
