#pragma once
// Planar pose in a module's map frame: metres, radians counter-clockwise from +x.
#include <cmath>
#include <numbers>

#include "floorcast/core/geometry.hpp"

namespace floorcast::core {

// Wraps an angle to [-pi, pi).
inline double wrap_angle(double a) {
  constexpr double kTwoPi = 2.0 * std::numbers::pi;
  a = std::fmod(a + std::numbers::pi, kTwoPi);
  if (a < 0) a += kTwoPi;
  return a - std::numbers::pi;
}

// Signed smallest difference a - b, in [-pi, pi).
inline double angle_diff(double a, double b) { return wrap_angle(a - b); }

struct Pose2 {
  double x = 0.0;
  double y = 0.0;
  double theta = 0.0;

  Vec2 position() const { return {x, y}; }

  // this ⊕ d: d expressed in this pose's frame, result in the parent frame.
  Pose2 compose(const Pose2& d) const {
    const double c = std::cos(theta), s = std::sin(theta);
    return {x + c * d.x - s * d.y, y + s * d.x + c * d.y, wrap_angle(theta + d.theta)};
  }
  Pose2 inverse() const {
    const double c = std::cos(theta), s = std::sin(theta);
    return {-c * x - s * y, s * x - c * y, wrap_angle(-theta)};
  }
  // The pose of `to` seen from this pose: inverse() ⊕ to.
  Pose2 between(const Pose2& to) const { return inverse().compose(to); }
  Vec2 transform(Vec2 p) const {
    const double c = std::cos(theta), s = std::sin(theta);
    return {x + c * p.x - s * p.y, y + s * p.x + c * p.y};
  }
};

}  // namespace floorcast::core
