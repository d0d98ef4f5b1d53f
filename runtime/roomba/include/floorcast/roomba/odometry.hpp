#pragma once
// Wheel odometry from the Roomba's encoder counts (packets 43/44), not from the distance and
// angle packets 19/20, which the 600-series firmware reports unreliably (DESIGN.md "Hardware
// facts"). The counts are unsigned 16 bit and wrap; the difference of two readings taken as a
// signed 16-bit number is the motion between them as long as a wheel turns fewer than 32768
// counts per sensor frame (at 500 mm/s and 15 ms: 17 counts).
#include <cstdint>

#include "floorcast/core/pose.hpp"
#include "floorcast/core/time.hpp"

namespace floorcast::roomba {

// Per-model constants, calibratable (docs/hardware.md). Defaults: Roomba 500/600 (OI spec,
// packets 43/44: 508.8 counts per revolution, 72.0 mm wheel diameter, 235 mm wheel base).
struct WheelGeometry {
  double counts_per_rev = 508.8;
  double wheel_diameter_m = 0.072;
  double wheel_base_m = 0.235;
  void validate() const;
  double metres_per_count() const;
};

// The signed count difference new - old of a wrapping 16-bit encoder.
inline int encoder_delta(std::uint16_t old_count, std::uint16_t new_count) {
  return std::int16_t(std::uint16_t(new_count - old_count));
}

struct OdometryPose {
  core::TimePoint stamp;
  core::Pose2 pose;  // robot frame at the first reading: x forward, y left (docs/frames.md)
};

// Integrates encoder readings into a pose in the odometry frame (docs/frames.md: wherever the
// encoders started). The first reading only sets the reference. Each step is the
// differential-drive arc approximated by a straight move at its midpoint heading (the second-
// order Runge-Kutta step; at 15 ms frames its error against the exact arc is far below the
// encoder quantum of 0.44 mm).
class WheelOdometry {
 public:
  explicit WheelOdometry(WheelGeometry g = {});
  OdometryPose update(std::uint16_t left_count, std::uint16_t right_count, core::TimePoint stamp);
  // After a reconnect: the next reading is checked against the last one before the gap. The
  // Roomba keeps driving on its last command while the link is down and its encoders keep
  // counting, so a change that the wheels could have made in the gap (at most
  // kMaxWheelSpeedMps, and a gap short enough that the 16-bit counts cannot have wrapped) is
  // integrated as one step; anything else (a power cycle reset the counts) only sets the new
  // reference, and the pose stays.
  void rebase() {
    bridging_ = started_;
    started_ = false;
  }
  static constexpr double kMaxWheelSpeedMps = 0.5;  // the OI's limit
  static constexpr double kMaxGapS = 20.0;          // 10 m at 0.5 m/s: well below a wrap (14.5 m)
  const OdometryPose& current() const { return current_; }
  const WheelGeometry& geometry() const { return g_; }

 private:
  const OdometryPose& integrate(double dl, double dr, std::uint16_t left_count,
                                std::uint16_t right_count);
  WheelGeometry g_;
  double m_per_count_;
  bool started_ = false;
  bool bridging_ = false;  // rebase()d: the next reading may carry the gap's motion
  std::uint16_t left_ = 0, right_ = 0;
  OdometryPose current_;
};

}  // namespace floorcast::roomba
