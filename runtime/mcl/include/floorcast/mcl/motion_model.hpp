#pragma once
// sample_motion_model_odometry (Thrun, Burgard & Fox 2005, Table 5.6, p. 136).
//
// Corrections to the thesis' appendix I (pseudo code 2), which this replaces: the appendix
// writes cos for the y update (it is sin), and drops the second rotation delta_rot2, so a
// robot that turns at the end of a segment never turns. Here the odometry increment between
// two odometry poses is decomposed into delta_rot1, delta_trans, delta_rot2 and each is
// perturbed, as in the book. Driving backwards: atan2 of a backward step points behind the
// robot, which would become a half turn + forward motion and inflate the rotation noise; the
// decomposition instead flips delta_rot1 by pi and makes delta_trans negative (as ROS AMCL's
// odometry model does), so the noise sees the small rotation that actually happened.
#include "floorcast/core/pose.hpp"
#include "floorcast/mcl/config.hpp"
#include "floorcast/mcl/rng.hpp"

namespace floorcast::mcl {

// The odometry increment in the book's three-part form. trans is signed (< 0 backwards).
struct OdometryDelta {
  double rot1 = 0.0;
  double trans = 0.0;
  double rot2 = 0.0;

  static OdometryDelta between(const core::Pose2& odom_prev, const core::Pose2& odom_now,
                               double min_translation_for_heading_m);
};

class MotionModel {
 public:
  explicit MotionModel(const MotionConfig& config) : config_(config) {}

  // Per-update: the standard deviations of the three perturbations for this increment.
  struct Noise {
    double rot1_sd, trans_sd, rot2_sd;
  };
  Noise noise_for(const OdometryDelta& u) const;

  // One sample of x_t ~ p(x_t | u_t, x_{t-1}).
  core::Pose2 sample(const core::Pose2& x, const OdometryDelta& u, const Noise& n, Rng& rng) const {
    const double r1 = u.rot1 - draw(n.rot1_sd, rng);
    const double tr = u.trans - draw(n.trans_sd, rng);
    const double r2 = u.rot2 - draw(n.rot2_sd, rng);
    const double heading = x.theta + r1;
    return {x.x + tr * std::cos(heading), x.y + tr * std::sin(heading), wrap_near(heading + r2)};
  }

  // core::wrap_angle without fmod for the common case of an angle within one turn of [-pi, pi).
  static double wrap_near(double a) {
    constexpr double kPi = 3.14159265358979323846, kTwoPi = 2 * kPi;
    if (a >= kPi)
      a -= kTwoPi;
    else if (a < -kPi)
      a += kTwoPi;
    return (a >= -kPi && a < kPi) ? a : core::wrap_angle(a);
  }

  // Zero-mean noise with standard deviation sd: Gaussian, or the triangular distribution of
  // Thrun et al. 2005, Table 5.4 (sqrt(6)/2 * (U(-sd, sd) + U(-sd, sd)), variance sd^2).
  double draw(double sd, Rng& rng) const {
    if (sd == 0.0) return 0.0;
    if (config_.noise == MotionNoise::Gaussian) return sd * rng.normal();
    constexpr double kHalfSqrt6 = 1.2247448713915890;
    return kHalfSqrt6 * sd * (rng.uniform(-1.0, 1.0) + rng.uniform(-1.0, 1.0));
  }

  const MotionConfig& config() const { return config_; }

 private:
  MotionConfig config_;
};

}  // namespace floorcast::mcl
