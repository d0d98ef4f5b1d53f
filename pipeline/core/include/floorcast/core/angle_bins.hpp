#pragma once
// Angle bins of the ray table: bin k has heading theta_k = angle0 + k * 2 pi / count
// (radians, counter-clockwise from the map's +x axis). floorcast writes angle0 = 0.
#include <cmath>
#include <numbers>

#include "floorcast/core/error.hpp"

namespace floorcast::core {

class AngleBins {
 public:
  static constexpr int kMaxCount = 3600;  // 0.1 degree

  explicit AngleBins(int count, double angle0_rad = 0.0) : count_(count), angle0_rad_(angle0_rad) {
    if (count < 1 || count > kMaxCount)
      fail("angle count ", count, " is out of range: expected 1..", kMaxCount);
    if (!std::isfinite(angle0_rad)) fail("angle of bin 0 is not finite");
    step_rad_ = 2.0 * std::numbers::pi / count;
  }

  int count() const { return count_; }
  double angle0_rad() const { return angle0_rad_; }
  double step_rad() const { return step_rad_; }
  double angle(int k) const { return angle0_rad_ + k * step_rad_; }

  // Index of the bin nearest to theta (any real angle), in [0, count).
  int nearest(double theta) const {
    const double t = (theta - angle0_rad_) / step_rad_;
    long k = std::lround(t) % count_;
    if (k < 0) k += count_;
    return int(k);
  }

  friend bool operator==(const AngleBins&, const AngleBins&) = default;

 private:
  int count_;
  double angle0_rad_;
  double step_rad_;
};

}  // namespace floorcast::core
