#include "floorcast/mcl/motion_model.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>

namespace floorcast::mcl {

OdometryDelta OdometryDelta::between(const core::Pose2& a, const core::Pose2& b,
                                     double min_translation_for_heading_m) {
  const double dx = b.x - a.x, dy = b.y - a.y;
  OdometryDelta u;
  u.trans = std::hypot(dx, dy);
  const double dtheta = core::angle_diff(b.theta, a.theta);
  if (u.trans < min_translation_for_heading_m) {
    u.rot1 = 0.0;  // turning in place (or standing): all the rotation is rot2
  } else {
    u.rot1 = core::angle_diff(std::atan2(dy, dx), a.theta);
    if (std::abs(u.rot1) > std::numbers::pi / 2) {  // driving backwards
      u.rot1 = core::wrap_angle(u.rot1 + std::numbers::pi);
      u.trans = -u.trans;
    }
  }
  u.rot2 = core::angle_diff(dtheta, u.rot1);
  return u;
}

MotionModel::Noise MotionModel::noise_for(const OdometryDelta& u) const {
  const auto& c = config_;
  const double t2 = u.trans * u.trans;
  double r12 = u.rot1 * u.rot1, r22 = u.rot2 * u.rot2;
  if (c.uncertain_short_direction) {
    // A translation shorter than its own standard deviation (with rot1 at its largest, 90
    // degrees) has no reliable direction: the measured rot1 says nothing about the true one.
    constexpr double kQuarter2 = (std::numbers::pi / 2) * (std::numbers::pi / 2);
    if (t2 < c.alpha3 * t2 + c.alpha4 * 2 * kQuarter2) {
      r12 = std::max(r12, kQuarter2);
      r22 = std::max(r22, kQuarter2);
    }
  }
  // Table 5.6: sample(alpha1 rot1^2 + alpha2 trans^2) etc.; the argument is a variance.
  return {std::sqrt(c.alpha1 * r12 + c.alpha2 * t2),
          std::sqrt(c.alpha3 * t2 + c.alpha4 * (r12 + r22)),
          std::sqrt(c.alpha1 * r22 + c.alpha2 * t2)};
}

}  // namespace floorcast::mcl
