#pragma once
// KLD-sampling (Fox 2003, "Adapting the sample size in particle filters through
// KLD-sampling"): the number of particles to resample to, from the number of (x, y, heading)
// bins the resampled particles occupy. Two ways, one per resampler:
//  - systematic_size(): the systematic comb of size n picks particle i about n w_i times, so
//    the bins the comb occupies are known before copying anything; n grows from min_count to
//    the bound for those bins until it is met.
//  - draw_multinomial(): Fox 2003, Table 1: draw one particle at a time until the count reaches
//    the bound for the bins so far.
// Sized for a capacity: allocates nothing per call.
#include <cstdint>
#include <span>

#include "floorcast/mcl/config.hpp"
#include "floorcast/mcl/particle_set.hpp"
#include "floorcast/mcl/resampling.hpp"
#include "floorcast/mcl/rng.hpp"

namespace floorcast::mcl {

class KldSizer {
 public:
  KldSizer(const ParticlesConfig& config, int capacity);

  // The bin of a pose (kld_bin_xy_m, kld_bin_theta_rad; heading taken in [0, 2 pi)).
  std::int64_t bin_key(double x, double y, double theta) const;

  // cdf: the cumulative weights of `particles`; pick: scratch of at least max_count entries
  // (holds the last comb). Returns n in [min_count, max_count].
  int systematic_size(std::span<const double> cdf, double offset, const ParticleSet& particles,
                      std::span<int> pick);
  // Draws into pick[0, m) with multinomial_select and returns m (<= max_count).
  int draw_multinomial(std::span<const double> cdf, Rng& rng, const ParticleSet& particles,
                       std::span<int> pick);

 private:
  ParticlesConfig config_;
  double inv_xy_, inv_theta_;
  BinSet bins_;
};

}  // namespace floorcast::mcl
