#pragma once
// Resampling (Thrun et al. 2005, Table 4.4, p. 110: low_variance_sampler) and the KLD bound
// (Fox 2003, "Adapting the sample size in particle filters through KLD-sampling", eq. 12).
//
// Correction to appendix IV: the comb's offset is drawn from [0, 1/N), not "[1, 1/N]"; an
// offset of 1 would start the comb past the last particle.
#include <cstdint>
#include <span>
#include <vector>

#include "floorcast/mcl/rng.hpp"

namespace floorcast::mcl {

// Fills cdf with the running sum of weights (which sum to 1); the last entry is set to exactly 1
// so that no comb tooth falls off the end through rounding.
void cumulative(std::span<const double> weights, std::span<double> cdf);

// Systematic (low-variance) resampling: n teeth u_m = (offset + m) / n with offset in [0, 1);
// out[m] = the first i with cdf[i] > u_m. Particle i is chosen floor(n w_i) or ceil(n w_i)
// times. cdf.size() particles, out.size() >= n.
void systematic_select(std::span<const double> cdf, int n, double offset, std::span<int> out);

// Multinomial resampling: n independent draws from the weights (binary search on the cdf).
void multinomial_select(std::span<const double> cdf, int n, Rng& rng, std::span<int> out);

// N_eff = 1 / sum w_i^2 for normalised weights.
double effective_sample_size(std::span<const double> weights);

// Standard normal quantile Phi^-1(p), 0 < p < 1 (Acklam's rational approximation refined by
// one Halley step: relative error below 1e-15 in double).
double normal_quantile(double p);

// Fox 2003, eq. 12 (Wilson-Hilferty): particles needed so that, with probability 1 - delta, the
// K-L divergence between the sample-based and the true posterior over k occupied bins stays
// below epsilon: (k-1)/(2 eps) * (1 - 2/(9(k-1)) + sqrt(2/(9(k-1))) z_{1-delta})^3. k <= 1 -> 1.
double kld_particle_bound(int k, double epsilon, double delta);

// A set of integer bin keys (x, y, heading bins) with no allocation after construction: open
// addressing, cleared in O(1) by a generation stamp.
class BinSet {
 public:
  explicit BinSet(int max_keys);
  void clear();
  // Inserts; returns the dense id of the key (0, 1, ... in order of first insertion).
  int insert(std::int64_t key);
  // The dense id, or -1.
  int find(std::int64_t key) const;
  int size() const { return size_; }

  static std::int64_t key(int ix, int iy, int it) {
    return (std::int64_t(ix) & 0x1FFFFF) | ((std::int64_t(iy) & 0x1FFFFF) << 21) |
           ((std::int64_t(it) & 0x1FFFFF) << 42);
  }

 private:
  std::size_t slot(std::int64_t key) const;
  std::vector<std::int64_t> keys_;
  std::vector<std::uint32_t> stamps_;
  std::vector<int> ids_;
  std::uint32_t generation_ = 1;
  std::size_t mask_ = 0;
  int size_ = 0;
  int max_keys_ = 0;
};

}  // namespace floorcast::mcl
