#include "floorcast/mcl/recovery.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <vector>

namespace floorcast::mcl {
namespace {

// The reference: the plain mean of the first 1 / alpha scans, the exponential average from there.
double reference_average(const std::vector<double>& w, double alpha) {
  const auto warm = std::size_t(std::lround(1.0 / alpha));
  double a = 0;
  for (std::size_t k = 0; k < w.size(); ++k) {
    if (k < warm) {
      a = 0;
      for (std::size_t j = 0; j <= k; ++j) a += w[j];
      a /= double(k + 1);
    } else {
      a = (1 - alpha) * a + alpha * w[k];
    }
  }
  return a;
}

TEST(RecoveryAverages, AreTheMeanOfTheFirstScansThenFollowTheirRates) {
  RecoveryConfig c;
  c.alpha_slow = 0.1;
  c.alpha_fast = 0.5;
  c.inject = true;  // off by default; the injection probability is lost() only when on
  RecoveryAverages r(c);
  EXPECT_EQ(r.lost(), 0.0);  // before any scan
  r.observe(0.8);
  EXPECT_EQ(r.w_slow(), 0.8);
  EXPECT_EQ(r.w_fast(), 0.8);
  EXPECT_EQ(r.lost(), 0.0);
  std::vector<double> w{0.8};
  for (int k = 1; k < 30; ++k) {
    w.push_back(k < 20 ? 0.5 + 0.1 * (k % 3) : 0.2);  // the fit drops at scan 20
    r.observe(w.back());
    EXPECT_NEAR(r.w_slow(), reference_average(w, c.alpha_slow), 1e-12) << k;
    EXPECT_NEAR(r.w_fast(), reference_average(w, c.alpha_fast), 1e-12) << k;
  }
  EXPECT_DOUBLE_EQ(r.lost(), 1.0 - r.w_fast() / r.w_slow());
  EXPECT_GT(r.lost(), 0.3);
  EXPECT_DOUBLE_EQ(r.injection_probability(), r.lost());
  r.reset();
  EXPECT_EQ(r.w_slow(), 0.0);
  EXPECT_EQ(r.lost(), 0.0);
  r.observe(0.3);  // a reset starts the mean again
  EXPECT_EQ(r.w_slow(), 0.3);
}

// The campus kidnap's pattern: the first scan of a module fits poorly (the cloud still spread),
// hundreds fit well, then the robot is carried away and the fit drops to a fifth. With the
// averages started at the first scan, w_slow stayed near that poor scan (alpha_slow = 0.001)
// and the lost value read 0 until the fit had fallen below it; the mean start sees the drop at
// once.
TEST(RecoveryAverages, ADropAfterAPoorFirstScanShowsAtOnce) {
  RecoveryConfig c;  // the defaults: alpha_slow 0.001, alpha_fast 0.1
  RecoveryAverages r(c);
  r.observe(0.5);
  for (int k = 0; k < 300; ++k) r.observe(2.3);
  EXPECT_EQ(r.lost(), 0.0);
  EXPECT_GT(r.w_slow(), 2.2);
  int scans = 0;
  while (r.lost() < 0.2 && scans < 100) {
    r.observe(0.5);
    ++scans;
  }
  EXPECT_LE(scans, 3);
}

TEST(RecoveryAverages, RestoredAveragesContinueAtTheirRates) {
  RecoveryConfig c;
  RecoveryAverages r(c);
  r.restore(2.0, 2.0);
  r.observe(1.0);
  EXPECT_DOUBLE_EQ(r.w_slow(), 2.0 + c.alpha_slow * (1.0 - 2.0));
  EXPECT_DOUBLE_EQ(r.w_fast(), 2.0 + c.alpha_fast * (1.0 - 2.0));
  r.restore(0, 0);  // the same as reset()
  r.observe(1.0);
  EXPECT_EQ(r.w_slow(), 1.0);
}

TEST(RecoveryAverages, NeverNegativeAndSwitchable) {
  RecoveryConfig c;
  c.inject = false;
  RecoveryAverages r(c);
  r.observe(0.2);
  r.observe(0.9);  // better than usual: w_fast > w_slow
  EXPECT_EQ(r.lost(), 0.0);
  for (int i = 0; i < 10; ++i) r.observe(1e-6);  // w_fast falls below w_slow
  EXPECT_LT(r.w_fast(), r.w_slow());
  EXPECT_GT(r.lost(), 0.0);
  EXPECT_EQ(r.injection_probability(), 0.0);  // the averages run, injection is off
}

TEST(RecoveryAverages, MeanLikelihoodIsPerBeamAndLeavesInjectedOut) {
  const std::vector<double> loglik{-36 * 1.0, -36 * 2.0, -36 * 50.0};
  const std::vector<std::uint8_t> none{0, 0, 0}, third{0, 0, 1}, all{1, 1, 1};
  const double e1 = std::exp(-1.0), e2 = std::exp(-2.0), e50 = std::exp(-50.0);
  EXPECT_DOUBLE_EQ(RecoveryAverages::mean_likelihood(loglik, none, 36), (e1 + e2 + e50) / 3);
  EXPECT_DOUBLE_EQ(RecoveryAverages::mean_likelihood(loglik, third, 36), (e1 + e2) / 2);
  // All injected (a fresh random cloud): every particle counts.
  EXPECT_DOUBLE_EQ(RecoveryAverages::mean_likelihood(loglik, all, 36), (e1 + e2 + e50) / 3);
}

}  // namespace
}  // namespace floorcast::mcl
