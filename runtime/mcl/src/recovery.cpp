#include "floorcast/mcl/recovery.hpp"

#include <algorithm>
#include <cmath>

#include "floorcast/core/error.hpp"

namespace floorcast::mcl {

double RecoveryAverages::mean_likelihood(std::span<const double> loglik,
                                         std::span<const std::uint8_t> injected, int beams) {
  const std::size_t n = loglik.size();
  double w_avg = 0;
  std::size_t counted = 0;
  for (std::size_t i = 0; i < n; ++i) {
    if (injected[i]) continue;
    w_avg += std::exp(loglik[i] / beams);
    ++counted;
  }
  if (counted == 0) {
    for (std::size_t i = 0; i < n; ++i) w_avg += std::exp(loglik[i] / beams);
    counted = n;
  }
  return w_avg / double(counted);
}

void RecoveryAverages::observe(double w_avg) {
  seen_ = std::min(seen_ + 1, 1e9);
  const double mean_step = 1.0 / seen_;  // 1 at the first scan: both start there
  w_slow_ += std::max(config_.alpha_slow, mean_step) * (w_avg - w_slow_);
  w_fast_ += std::max(config_.alpha_fast, mean_step) * (w_avg - w_fast_);
}

double RecoveryAverages::lost() const {
  return w_slow_ > 0 ? std::max(0.0, 1.0 - w_fast_ / w_slow_) : 0.0;
}

void RecoveryAverages::restore(double w_slow, double w_fast) {
  if (!(w_slow >= 0) || !(w_fast >= 0) || !std::isfinite(w_slow) || !std::isfinite(w_fast))
    core::fail("mcl: recovery averages ", w_slow, " and ", w_fast,
               ": expected non-negative and finite");
  w_slow_ = w_slow;
  w_fast_ = w_fast;
  seen_ = w_slow > 0 || w_fast > 0 ? 1e9 : 0;
}

}  // namespace floorcast::mcl
