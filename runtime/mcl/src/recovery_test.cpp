#include "floorcast/mcl/recovery.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <vector>

namespace floorcast::mcl {
namespace {

TEST(RecoveryAverages, StartAtTheFirstMeasurementThenFollowTheirRates) {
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
  r.observe(0.4);  // the scans fit worse: w_fast drops faster
  EXPECT_DOUBLE_EQ(r.w_slow(), 0.8 + 0.1 * (0.4 - 0.8));
  EXPECT_DOUBLE_EQ(r.w_fast(), 0.8 + 0.5 * (0.4 - 0.8));
  EXPECT_DOUBLE_EQ(r.lost(), 1.0 - 0.6 / 0.76);
  EXPECT_DOUBLE_EQ(r.injection_probability(), r.lost());
  r.reset();
  EXPECT_EQ(r.w_slow(), 0.0);
  EXPECT_EQ(r.lost(), 0.0);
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
