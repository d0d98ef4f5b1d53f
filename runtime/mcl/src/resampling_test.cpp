#include "floorcast/mcl/resampling.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <vector>

namespace floorcast::mcl {
namespace {

std::vector<double> random_weights(int n, Rng& rng, double skew) {
  std::vector<double> w(static_cast<std::size_t>(n));
  double s = 0;
  for (auto& x : w) s += (x = std::pow(rng.uniform(), skew));
  for (auto& x : w) x /= s;
  return w;
}

TEST(Resampling, SystematicCountsWithinOneOfNw) {
  Rng rng(11);
  for (int trial = 0; trial < 50; ++trial) {
    const int n = 1 + int(rng.below(300));
    const auto w = random_weights(n, rng, 1.0 + 4.0 * rng.uniform());
    std::vector<double> cdf(w.size());
    cumulative(w, cdf);
    const int m = 1 + int(rng.below(600));
    std::vector<int> out(static_cast<std::size_t>(m));
    systematic_select(cdf, m, rng.uniform(), out);
    std::vector<int> count(w.size(), 0);
    for (int i : out) ++count[std::size_t(i)];
    for (std::size_t i = 0; i < w.size(); ++i) {
      EXPECT_GE(count[i], std::floor(m * w[i]) - 1e-9) << "trial " << trial << " i " << i;
      EXPECT_LE(count[i], std::ceil(m * w[i]) + 1e-9) << "trial " << trial << " i " << i;
    }
  }
}

TEST(Resampling, MultinomialCountsAverageToNw) {
  Rng rng(5);
  const std::vector<double> w = {0.5, 0.25, 0.125, 0.125};
  std::vector<double> cdf(w.size());
  cumulative(w, cdf);
  const int m = 200000;
  std::vector<int> out(static_cast<std::size_t>(m));
  multinomial_select(cdf, m, rng, out);
  std::vector<int> count(w.size(), 0);
  for (int i : out) ++count[std::size_t(i)];
  for (std::size_t i = 0; i < w.size(); ++i)
    EXPECT_NEAR(count[i], m * w[i], 5 * std::sqrt(m * w[i] * (1 - w[i])));
}

TEST(Resampling, EffectiveSampleSize) {
  EXPECT_DOUBLE_EQ(effective_sample_size(std::vector<double>(8, 0.125)), 8.0);
  EXPECT_DOUBLE_EQ(effective_sample_size(std::vector<double>{1.0, 0, 0}), 1.0);
}

TEST(Resampling, NormalQuantileMatchesTables) {
  EXPECT_NEAR(normal_quantile(0.5), 0.0, 1e-15);
  EXPECT_NEAR(normal_quantile(0.99), 2.3263478740408408, 1e-12);
  EXPECT_NEAR(normal_quantile(0.975), 1.9599639845400540, 1e-12);
  EXPECT_NEAR(normal_quantile(0.001), -3.0902323061678132, 1e-12);
  EXPECT_THROW(normal_quantile(1.0), std::exception);
}

// Fox 2003: the bound approximates chi^2_{k-1, 1-delta} / (2 epsilon). Chi-square quantiles
// from the tables (df = 10, 100, 1000 at 0.99): 23.209, 135.807, 1106.969.
TEST(Resampling, KldBoundApproximatesChiSquareQuantile) {
  EXPECT_EQ(kld_particle_bound(1, 0.05, 0.01), 1.0);
  EXPECT_NEAR(kld_particle_bound(11, 0.05, 0.01), 23.209 / 0.1, 23.209 / 0.1 * 0.005);
  EXPECT_NEAR(kld_particle_bound(101, 0.05, 0.01), 135.807 / 0.1, 135.807 / 0.1 * 0.002);
  EXPECT_NEAR(kld_particle_bound(1001, 0.05, 0.01), 1106.969 / 0.1, 1106.969 / 0.1 * 0.001);
  // Monotone in k, inversely proportional to epsilon.
  EXPECT_LT(kld_particle_bound(50, 0.05, 0.01), kld_particle_bound(51, 0.05, 0.01));
  EXPECT_NEAR(kld_particle_bound(50, 0.025, 0.01), 2 * kld_particle_bound(50, 0.05, 0.01), 1e-9);
}

TEST(Resampling, BinSetDenseIdsAndClear) {
  BinSet s(100);
  EXPECT_EQ(s.insert(BinSet::key(1, 2, 3)), 0);
  EXPECT_EQ(s.insert(BinSet::key(-1, 2, 3)), 1);
  EXPECT_EQ(s.insert(BinSet::key(1, 2, 3)), 0);
  EXPECT_EQ(s.find(BinSet::key(-1, 2, 3)), 1);
  EXPECT_EQ(s.find(BinSet::key(9, 9, 9)), -1);
  EXPECT_EQ(s.size(), 2);
  s.clear();
  EXPECT_EQ(s.size(), 0);
  EXPECT_EQ(s.find(BinSet::key(1, 2, 3)), -1);
  for (int i = 0; i < 100; ++i) s.insert(BinSet::key(i, -i, i % 7));
  EXPECT_EQ(s.size(), 100);
  EXPECT_THROW(s.insert(BinSet::key(1000, 0, 0)), std::exception);
}

}  // namespace
}  // namespace floorcast::mcl
