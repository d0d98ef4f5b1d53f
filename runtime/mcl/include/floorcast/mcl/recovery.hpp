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

  // Folds in one scan's w_avg. Each average is the plain mean of the scans so far until it
  // has seen 1 / alpha of them, and the exponential average with its alpha from then on: the
  // step of the k-th scan is max(alpha, 1 / k). Table 8.3 leaves the start open; starting at 0
  // makes w_fast / w_slow = alpha_fast / alpha_slow for the first hundreds of updates, and
  // starting at the first scan (ROS amcl) leaves w_slow near that one scan for about
  // 1 / alpha_slow = 1000 updates: on the campus demo the first scan of a module, taken by a
  // cloud still spread over the door, fitted 4 times worse than the tracking did, so w_slow
  // sat at a quarter of the usual fit and a kidnap showed as lost only once the fit had fallen
  // below that, 4 s later (the mean is the bias-corrected start of an exponential average).
  void observe(double w_avg);
  // Forget the history (a new cloud).
  void reset() {
    w_slow_ = w_fast_ = 0.0;
    seen_ = 0;
  }
  // Continue from averages measured before (non-negative, finite; 0 and 0 is reset()), as
  // averages of a long history: both continue at their alpha.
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
  double seen_ = 0;  // scans folded in since the reset (a restore counts as a long history)
};

}  // namespace floorcast::mcl
