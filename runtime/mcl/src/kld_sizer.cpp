#include "floorcast/mcl/kld_sizer.hpp"

#include <algorithm>
#include <cmath>

#include "floorcast/core/fast_math.hpp"

namespace floorcast::mcl {

KldSizer::KldSizer(const ParticlesConfig& config, int capacity)
    : config_(config),
      inv_xy_(1.0 / config.kld_bin_xy_m),
      inv_theta_(1.0 / config.kld_bin_theta_rad),
      bins_(capacity) {}

std::int64_t KldSizer::bin_key(double x, double y, double theta) const {
  return BinSet::key(int(std::floor(x * inv_xy_)), int(std::floor(y * inv_xy_)),
                     int(std::floor(core::heading_0_2pi(theta) * inv_theta_)));
}

int KldSizer::systematic_size(std::span<const double> cdf, double offset,
                              const ParticleSet& particles, std::span<int> pick) {
  const auto& pc = config_;
  int n = pc.min_count;
  for (int iter = 0; iter < 32; ++iter) {
    systematic_select(cdf, n, offset, pick);
    bins_.clear();
    int last = -1;
    for (int m = 0; m < n; ++m) {
      const int i = pick[std::size_t(m)];
      if (i == last) continue;  // the comb visits particles in order: repeats are adjacent
      last = i;
      bins_.insert(bin_key(particles.x(i), particles.y(i), particles.theta(i)));
    }
    const double bound = kld_particle_bound(bins_.size(), pc.kld_epsilon, pc.kld_delta);
    const int need =
        int(std::min<double>(pc.max_count, std::max<double>(pc.min_count, std::ceil(bound))));
    if (need <= n) return n;
    n = need;
  }
  return n;
}

int KldSizer::draw_multinomial(std::span<const double> cdf, Rng& rng, const ParticleSet& particles,
                               std::span<int> pick) {
  const auto& pc = config_;
  bins_.clear();
  int m = 0;
  double bound = pc.min_count;
  while (m < pc.max_count && (m < pc.min_count || m < bound)) {
    multinomial_select(cdf, 1, rng, pick.subspan(std::size_t(m), 1));
    const int i = pick[std::size_t(m)];
    const int before = bins_.size();
    bins_.insert(bin_key(particles.x(i), particles.y(i), particles.theta(i)));
    if (bins_.size() != before)
      bound = kld_particle_bound(bins_.size(), pc.kld_epsilon, pc.kld_delta);
    ++m;
  }
  return m;
}

}  // namespace floorcast::mcl
