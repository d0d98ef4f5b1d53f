#pragma once
// Branch-cheap angle and floor helpers for the filter's per-particle loops, where a libm call
// per particle shows in the profile.
#include <cmath>
#include <numbers>

namespace floorcast::core {

// theta in [0, 2 pi). Headings already in [-pi, pi) (every particle's) take no fmod.
inline double heading_0_2pi(double theta) {
  constexpr double kTwoPi = 2.0 * std::numbers::pi;
  if (theta >= 0 && theta < kTwoPi) return theta;
  if (theta < 0 && theta >= -kTwoPi) return theta + kTwoPi >= kTwoPi ? 0.0 : theta + kTwoPi;
  double t = std::fmod(theta, kTwoPi);
  if (t < 0) t += kTwoPi;
  return t >= kTwoPi ? 0.0 : t;
}

// floor(): the x86-64 baseline has no SSE4.1 round instruction, so std::floor is a libm call
// there. Exact for |v| < 2^31 (all grid indices).
inline double fast_floor(double v) {
  const double t = double(static_cast<long long>(v));
  return t > v ? t - 1.0 : t;
}

}  // namespace floorcast::core
