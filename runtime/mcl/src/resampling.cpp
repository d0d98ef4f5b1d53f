#include "floorcast/mcl/resampling.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>

#include "floorcast/core/error.hpp"

namespace floorcast::mcl {

void cumulative(std::span<const double> w, std::span<double> cdf) {
  double s = 0;
  for (std::size_t i = 0; i < w.size(); ++i) cdf[i] = (s += w[i]);
  if (!w.empty()) cdf[w.size() - 1] = 1.0;
}

void systematic_select(std::span<const double> cdf, int n, double offset, std::span<int> out) {
  const double step = 1.0 / n;
  std::size_t i = 0;
  const std::size_t last = cdf.size() - 1;
  for (int m = 0; m < n; ++m) {
    const double u = (offset + m) * step;
    while (i < last && cdf[i] <= u) ++i;
    out[std::size_t(m)] = int(i);
  }
}

void multinomial_select(std::span<const double> cdf, int n, Rng& rng, std::span<int> out) {
  for (int m = 0; m < n; ++m) {
    const double u = rng.uniform();
    const auto it = std::upper_bound(cdf.begin(), cdf.end() - 1, u);
    out[std::size_t(m)] = int(it - cdf.begin());
  }
}

double effective_sample_size(std::span<const double> w) {
  double s = 0;
  for (double x : w) s += x * x;
  return s > 0 ? 1.0 / s : 0.0;
}

double normal_quantile(double p) {
  if (!(p > 0 && p < 1)) core::fail("normal_quantile: p = ", p, " must be in (0, 1)");
  // P. J. Acklam, "An algorithm for computing the inverse normal cumulative distribution".
  static const double a[] = {-3.969683028665376e+01, 2.209460984245205e+02,  -2.759285104469687e+02,
                             1.383577518672690e+02,  -3.066479806614716e+01, 2.506628277459239e+00};
  static const double b[] = {-5.447609879822406e+01, 1.615858368580409e+02, -1.556989798598866e+02,
                             6.680131188771972e+01, -1.328068155288572e+01};
  static const double c[] = {-7.784894002430293e-03, -3.223964580411365e-01, -2.400758277161838e+00,
                             -2.549732539343734e+00, 4.374664141464968e+00,  2.938163982698783e+00};
  static const double d[] = {7.784695709041462e-03, 3.224671290700398e-01, 2.445134137142996e+00,
                             3.754408661907416e+00};
  const double lo = 0.02425;
  double x;
  if (p < lo) {
    const double q = std::sqrt(-2 * std::log(p));
    x = (((((c[0] * q + c[1]) * q + c[2]) * q + c[3]) * q + c[4]) * q + c[5]) /
        ((((d[0] * q + d[1]) * q + d[2]) * q + d[3]) * q + 1);
  } else if (p <= 1 - lo) {
    const double q = p - 0.5, r = q * q;
    x = (((((a[0] * r + a[1]) * r + a[2]) * r + a[3]) * r + a[4]) * r + a[5]) * q /
        (((((b[0] * r + b[1]) * r + b[2]) * r + b[3]) * r + b[4]) * r + 1);
  } else {
    const double q = std::sqrt(-2 * std::log(1 - p));
    x = -(((((c[0] * q + c[1]) * q + c[2]) * q + c[3]) * q + c[4]) * q + c[5]) /
        ((((d[0] * q + d[1]) * q + d[2]) * q + d[3]) * q + 1);
  }
  // One Halley step on Phi(x) - p.
  const double e = 0.5 * std::erfc(-x / std::numbers::sqrt2) - p;
  const double u = e * std::sqrt(2 * std::numbers::pi) * std::exp(x * x / 2);
  return x - u / (1 + x * u / 2);
}

double kld_particle_bound(int k, double epsilon, double delta) {
  if (k <= 1) return 1.0;
  const double km1 = k - 1;
  const double a = 2.0 / (9.0 * km1);
  const double z = normal_quantile(1.0 - delta);
  const double t = 1.0 - a + std::sqrt(a) * z;
  return km1 / (2.0 * epsilon) * t * t * t;
}

BinSet::BinSet(int max_keys) : max_keys_(max_keys) {
  std::size_t cap = 16;
  while (cap < 2 * std::size_t(std::max(max_keys, 1))) cap <<= 1;
  keys_.resize(cap);
  stamps_.assign(cap, 0);
  ids_.resize(cap);
  mask_ = cap - 1;
}

void BinSet::clear() {
  size_ = 0;
  if (++generation_ == 0) {  // wrapped: really clear once every 2^32 uses
    std::fill(stamps_.begin(), stamps_.end(), 0);
    generation_ = 1;
  }
}

std::size_t BinSet::slot(std::int64_t key) const {
  std::uint64_t h = std::uint64_t(key) * 0x9E3779B97F4A7C15ULL;
  return (h >> 20) & mask_;
}

int BinSet::insert(std::int64_t key) {
  for (std::size_t s = slot(key);; s = (s + 1) & mask_) {
    if (stamps_[s] != generation_) {
      if (size_ >= max_keys_) core::fail("BinSet: more than ", max_keys_, " keys");
      stamps_[s] = generation_;
      keys_[s] = key;
      ids_[s] = size_;
      return size_++;
    }
    if (keys_[s] == key) return ids_[s];
  }
}

int BinSet::find(std::int64_t key) const {
  for (std::size_t s = slot(key);; s = (s + 1) & mask_) {
    if (stamps_[s] != generation_) return -1;
    if (keys_[s] == key) return ids_[s];
  }
}

}  // namespace floorcast::mcl
