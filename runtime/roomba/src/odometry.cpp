#include "floorcast/roomba/odometry.hpp"

#include <cmath>
#include <numbers>

#include "floorcast/core/error.hpp"

namespace floorcast::roomba {

void WheelGeometry::validate() const {
  if (!(counts_per_rev > 0) || !std::isfinite(counts_per_rev))
    core::fail("roomba: counts_per_rev ", counts_per_rev, " must be > 0");
  if (!(wheel_diameter_m > 0.01 && wheel_diameter_m < 1.0))
    core::fail("roomba: wheel_diameter_m ", wheel_diameter_m, " outside (0.01, 1) m");
  if (!(wheel_base_m > 0.05 && wheel_base_m < 2.0))
    core::fail("roomba: wheel_base_m ", wheel_base_m, " outside (0.05, 2) m");
}

double WheelGeometry::metres_per_count() const {
  return std::numbers::pi * wheel_diameter_m / counts_per_rev;
}

WheelOdometry::WheelOdometry(WheelGeometry g) : g_(g) {
  g_.validate();
  m_per_count_ = g_.metres_per_count();
}

OdometryPose WheelOdometry::update(std::uint16_t left_count, std::uint16_t right_count,
                                   core::TimePoint stamp) {
  const core::TimePoint previous = current_.stamp;
  current_.stamp = stamp;
  if (!started_) {
    started_ = true;
    const bool bridge = bridging_;
    bridging_ = false;
    if (bridge) {
      const double gap_s = core::to_seconds(stamp - previous);
      const double reach_m = kMaxWheelSpeedMps * gap_s + 2 * m_per_count_;
      const double dl = encoder_delta(left_, left_count) * m_per_count_;
      const double dr = encoder_delta(right_, right_count) * m_per_count_;
      if (gap_s >= 0 && gap_s <= kMaxGapS && std::abs(dl) <= reach_m && std::abs(dr) <= reach_m)
        return integrate(dl, dr, left_count, right_count);
    }
    left_ = left_count;
    right_ = right_count;
    return current_;
  }
  const double dl = encoder_delta(left_, left_count) * m_per_count_;
  const double dr = encoder_delta(right_, right_count) * m_per_count_;
  return integrate(dl, dr, left_count, right_count);
}

const OdometryPose& WheelOdometry::integrate(double dl, double dr, std::uint16_t left_count,
                                             std::uint16_t right_count) {
  left_ = left_count;
  right_ = right_count;
  const double ds = 0.5 * (dl + dr);
  const double dth = (dr - dl) / g_.wheel_base_m;
  core::Pose2& p = current_.pose;
  const double mid = p.theta + 0.5 * dth;
  p.x += ds * std::cos(mid);
  p.y += ds * std::sin(mid);
  p.theta = core::wrap_angle(p.theta + dth);
  return current_;
}

}  // namespace floorcast::roomba
