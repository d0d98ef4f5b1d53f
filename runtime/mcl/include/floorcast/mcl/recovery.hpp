#pragma once
// The averages of augmented MCL (Thrun et al. 2005, Table 8.3, p. 258): a slow and a fast
// exponential average of the mean measurement likelihood; their ratio says how much worse the
// scans fit now than they usually do, and sets the probability of injecting random particles.
#include <cstdint>
#include <span>

#include "floorcast/mcl/config.hpp"

namespace floorcast::mcl {

class RecoveryAverages {
 public:
  explicit RecoveryAverages(const RecoveryConfig& config) : config_(config) {}

  // w_avg of one scan: the mean over the particles of the per-beam (geometric mean)
  // likelihood exp(loglik / beams), so that it stays in floating range for any beam count and
  // means the same for 36 or 360 beams. Particles with injected[i] != 0 (injected at the last
  // resampling) are left out: they are random poses that fit badly by design, and counting
  // them pulls w_avg down by the injected share, which raises the injection rate, which pulls
  // w_avg down further (the feedback that makes ROS AMCL reset both averages after every
  // injection). All particles count when all were injected.
  static double mean_likelihood(std::span<const double> loglik,
                                std::span<const std::uint8_t> injected, int beams);

  // Folds in one scan's w_avg. Both averages start at the first measurement, not at 0 (Table
  // 8.3 leaves this open; starting at 0 makes w_fast / w_slow = alpha_fast / alpha_slow for the
  // first hundreds of updates, which disables recovery exactly when a bad start needs it).
  void observe(double w_avg);
  // Forget the history (a new cloud).
  void reset() { w_slow_ = w_fast_ = 0.0; }
  // Continue from averages measured before (non-negative, finite; 0 and 0 is reset()).
  void restore(double w_slow, double w_fast);

  double w_slow() const { return w_slow_; }
  double w_fast() const { return w_fast_; }
  // max(0, 1 - w_fast / w_slow): near 0 while the scans fit as well as usual, towards 1 when
  // lost; 0 before the first scan.
  double lost() const;
  // The probability that a resampled slot is a random pose: lost(), or 0 with recovery.inject
  // off.
  double injection_probability() const { return config_.inject ? lost() : 0.0; }

 private:
  RecoveryConfig config_;
  double w_slow_ = 0.0, w_fast_ = 0.0;
};

}  // namespace floorcast::mcl
