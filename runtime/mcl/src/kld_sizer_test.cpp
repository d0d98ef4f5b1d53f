#include "floorcast/mcl/kld_sizer.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <vector>

namespace floorcast::mcl {
namespace {

ParticleSet uniform_cloud(int n, double spread_m, Rng& rng) {
  ParticleSet p(n);
  p.resize(n);
  for (int i = 0; i < n; ++i) {
    p.set_pose(i, {spread_m * rng.uniform(), spread_m * rng.uniform(), rng.uniform(-3.14, 3.14)});
    p.weight(i) = 1.0 / n;
  }
  return p;
}

struct World {
  ParticlesConfig c;
  std::vector<double> cdf;
  std::vector<int> pick;
  explicit World(const ParticleSet& p) : cdf(std::size_t(p.size())) {
    c.kld = true;
    c.min_count = 100;
    c.max_count = 5000;
    cumulative(p.weights(), cdf);
    pick.resize(std::size_t(c.max_count));
  }
};

TEST(KldSizer, BinKeysFollowTheBinSizes) {
  ParticlesConfig c;
  c.kld_bin_xy_m = 0.5;
  c.kld_bin_theta_rad = 0.5;
  const KldSizer k(c, 10);
  EXPECT_EQ(k.bin_key(0.1, 0.1, 0.1), k.bin_key(0.4, 0.49, 0.4));
  EXPECT_NE(k.bin_key(0.1, 0.1, 0.1), k.bin_key(0.6, 0.1, 0.1));
  EXPECT_NE(k.bin_key(-0.1, 0.1, 0.1), k.bin_key(0.1, 0.1, 0.1));  // floor, not truncation
  EXPECT_EQ(k.bin_key(0, 0, -0.1), k.bin_key(0, 0, 2 * 3.141592653589793 - 0.1));  // wraps
}

TEST(KldSizer, ATightCloudNeedsTheMinimumASpreadOneTheBound) {
  Rng rng(3);
  for (double spread : {0.01, 20.0}) {
    const ParticleSet p = uniform_cloud(5000, spread, rng);
    World w(p);
    KldSizer k(w.c, p.capacity());
    const int n = k.systematic_size(w.cdf, 0.5, p, w.pick);
    EXPECT_GE(n, w.c.min_count);
    EXPECT_LE(n, w.c.max_count);
    // The comb of size n occupies some bins; n meets the bound for them (or the maximum).
    systematic_select(w.cdf, n, 0.5, w.pick);
    BinSet bins(5000);
    for (int m = 0; m < n; ++m) {
      const int i = w.pick[std::size_t(m)];
      bins.insert(k.bin_key(p.x(i), p.y(i), p.theta(i)));
    }
    const double bound = kld_particle_bound(bins.size(), w.c.kld_epsilon, w.c.kld_delta);
    EXPECT_TRUE(n >= std::ceil(bound) || n == w.c.max_count) << spread << ": " << n;
    if (spread < 1) {
      EXPECT_LT(n, 1000) << "a tight cloud occupies few bins";
    } else {
      EXPECT_EQ(n, w.c.max_count) << "20 m x 20 m x 360 degrees needs them all";
    }
  }
}

TEST(KldSizer, MultinomialDrawsStopAtTheBound) {
  Rng rng(4);
  const ParticleSet p = uniform_cloud(5000, 0.3, rng);
  World w(p);
  KldSizer k(w.c, p.capacity());
  Rng draw(9);
  const int m = k.draw_multinomial(w.cdf, draw, p, w.pick);
  ASSERT_GE(m, w.c.min_count);
  ASSERT_LE(m, w.c.max_count);
  BinSet bins(5000);
  for (int i = 0; i < m; ++i) {
    const int j = w.pick[std::size_t(i)];
    ASSERT_GE(j, 0);
    ASSERT_LT(j, p.size());
    bins.insert(k.bin_key(p.x(j), p.y(j), p.theta(j)));
  }
  // It stopped at the first count that met the bound for the bins drawn so far.
  const double bound = kld_particle_bound(bins.size(), w.c.kld_epsilon, w.c.kld_delta);
  EXPECT_TRUE(m >= bound || m == w.c.max_count) << m << " < " << bound;
}

}  // namespace
}  // namespace floorcast::mcl
