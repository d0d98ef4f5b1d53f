#include "floorcast/mcl/motion_model.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

namespace floorcast::mcl {
namespace {

struct Moments {
  double mx = 0, my = 0, mt = 0, vx = 0, vy = 0, vt = 0, cyt = 0;
};

Moments sample_moments(const MotionModel& m, const OdometryDelta& u, int n, std::uint64_t seed) {
  Rng rng(seed);
  const auto noise = m.noise_for(u);
  Moments s;
  std::vector<core::Pose2> p(static_cast<std::size_t>(n));
  for (auto& q : p) {
    q = m.sample({0, 0, 0}, u, noise, rng);
    s.mx += q.x;
    s.my += q.y;
    s.mt += q.theta;
  }
  s.mx /= n;
  s.my /= n;
  s.mt /= n;
  for (const auto& q : p) {
    s.vx += (q.x - s.mx) * (q.x - s.mx);
    s.vy += (q.y - s.my) * (q.y - s.my);
    s.vt += (q.theta - s.mt) * (q.theta - s.mt);
    s.cyt += (q.y - s.my) * (q.theta - s.mt);
  }
  s.vx /= n - 1;
  s.vy /= n - 1;
  s.vt /= n - 1;
  s.cyt /= n - 1;
  return s;
}

// Straight motion of T metres: rot1_hat ~ N(0, a), trans_hat ~ N(T, b), rot2_hat ~ N(0, a) with
// a = alpha2 T^2, b = alpha3 T^2 (rot1 = rot2 = 0). Exactly:
//   E[x] = T e^{-a/2}, E[y] = 0, Var(y) = (T^2 + b)(1 - e^{-2a})/2,
//   Var(x) = (T^2 + b)(1 + e^{-2a})/2 - T^2 e^{-a}, Var(theta) = 2a, Cov(y, theta) = T a e^{-a/2}.
void check_straight(MotionNoise kind) {
  MotionConfig c;
  c.alpha1 = 0.0;
  c.alpha2 = 0.05;
  c.alpha3 = 0.02;
  c.alpha4 = 0.0;
  c.noise = kind;
  const MotionModel m(c);
  const double T = 1.0;
  const OdometryDelta u = OdometryDelta::between({0, 0, 0}, {T, 0, 0}, 0.01);
  ASSERT_NEAR(u.rot1, 0, 1e-15);
  ASSERT_NEAR(u.rot2, 0, 1e-15);
  const int n = 400000;
  const Moments s = sample_moments(m, u, n, 7);
  const double a = c.alpha2 * T * T, b = c.alpha3 * T * T;
  const double ex = T * std::exp(-a / 2);
  const double vy = (T * T + b) * (1 - std::exp(-2 * a)) / 2;
  const double vx = (T * T + b) * (1 + std::exp(-2 * a)) / 2 - T * T * std::exp(-a);
  const double vt = 2 * a, cyt = T * a * std::exp(-a / 2);
  // Tolerances: 5 standard errors of each estimate (variance of a variance ~ 2 sigma^4 / n for
  // near-Gaussian samples, with a margin for the triangular's lighter tails / products).
  EXPECT_NEAR(s.mx, ex, 5 * std::sqrt(vx / n));
  EXPECT_NEAR(s.my, 0, 5 * std::sqrt(vy / n));
  EXPECT_NEAR(s.mt, 0, 5 * std::sqrt(vt / n));
  EXPECT_NEAR(s.vx, vx, 6 * vx * std::sqrt(2.0 / n) + 1e-5);
  EXPECT_NEAR(s.vy, vy, 6 * vy * std::sqrt(2.0 / n));
  EXPECT_NEAR(s.vt, vt, 6 * vt * std::sqrt(2.0 / n));
  EXPECT_NEAR(s.cyt, cyt, 6 * std::sqrt(vy * vt / n));
}

TEST(MotionModel, StraightLineMomentsMatchAnalyticGaussian) {
  check_straight(MotionNoise::Gaussian);
}

// Triangular noise: the moments that do not depend on the distribution's shape. Var(theta) =
// 2 alpha2 T^2 and E[x^2 + y^2] = E[trans_hat^2] = T^2 + alpha3 T^2.
TEST(MotionModel, StraightLineMomentsTriangular) {
  MotionConfig c;
  c.alpha1 = 0.0;
  c.alpha2 = 0.05;
  c.alpha3 = 0.02;
  c.alpha4 = 0.0;
  c.noise = MotionNoise::Triangular;
  const MotionModel m(c);
  const OdometryDelta u = OdometryDelta::between({0, 0, 0}, {1, 0, 0}, 0.01);
  const int n = 400000;
  const Moments s = sample_moments(m, u, n, 7);
  EXPECT_NEAR(s.mt, 0, 5 * std::sqrt(0.1 / n));
  EXPECT_NEAR(s.vt, 0.1, 6 * 0.1 * std::sqrt(2.0 / n));
  EXPECT_NEAR(s.vx + s.vy + s.mx * s.mx + s.my * s.my, 1.02, 5 * std::sqrt(2 * 0.02 / n) + 1e-4);
  EXPECT_NEAR(s.my, 0, 5 * std::sqrt(s.vy / n));
  // The triangular distribution is bounded: |noise| <= sqrt(6) sd.
  Rng rng(1);
  for (int i = 0; i < 100000; ++i) EXPECT_LE(std::abs(m.draw(1.0, rng)), std::sqrt(6.0) + 1e-12);
}

// Turning in place by phi: rot1 = 0, rot2 = phi, trans = 0. theta' ~ phi - N(0, alpha1 phi^2)
// (rot1's noise is alpha1 * 0), x = y = 0 exactly.
TEST(MotionModel, TurnInPlace) {
  MotionConfig c;
  const MotionModel m(c);
  const double phi = 1.0;
  const OdometryDelta u = OdometryDelta::between({0, 0, 0}, {0, 0, phi}, 0.01);
  EXPECT_EQ(u.rot1, 0.0);
  EXPECT_EQ(u.trans, 0.0);
  EXPECT_NEAR(u.rot2, phi, 1e-15);
  const int n = 200000;
  const Moments s = sample_moments(m, u, n, 3);
  EXPECT_NEAR(s.mt, phi, 5 * std::sqrt(c.alpha1 / n));
  EXPECT_NEAR(s.vt, c.alpha1 * phi * phi, 6 * c.alpha1 * std::sqrt(2.0 / n));
  // x^2 + y^2 = trans_hat^2 with trans_hat ~ N(0, alpha4 (rot1^2 + rot2^2)) = N(0, alpha4 phi^2).
  const double v = c.alpha4 * phi * phi;
  EXPECT_NEAR(s.vx + s.vy + s.mx * s.mx + s.my * s.my, v, 6 * v * std::sqrt(2.0 / n));
}

// The decomposition recomposes to the odometry increment (zero noise), forwards and backwards,
// and the appendix's two slips (cos for y, no delta_rot2) would both core::fail this.
TEST(MotionModel, DecompositionIsExactIncludingBackwards) {
  MotionConfig c;
  c.alpha1 = c.alpha2 = c.alpha3 = c.alpha4 = 0;
  const MotionModel m(c);
  Rng rng(1);
  const core::Pose2 a{1.0, 2.0, 0.3};
  for (const core::Pose2 d : {core::Pose2{0.5, 0.2, 0.4}, core::Pose2{-0.5, 0.1, -0.2},
                              core::Pose2{-0.3, -0.3, 2.5}, core::Pose2{0.0, 0.7, -1.0}}) {
    const core::Pose2 b = a.compose(d);
    const OdometryDelta u = OdometryDelta::between(a, b, 0.01);
    EXPECT_LE(std::abs(u.rot1), std::numbers::pi / 2 + 1e-12);
    const core::Pose2 x0{-4.0, 3.0, -2.0};
    const core::Pose2 got = m.sample(x0, u, m.noise_for(u), rng);
    const core::Pose2 want = x0.compose(d);
    EXPECT_NEAR(got.x, want.x, 1e-12);
    EXPECT_NEAR(got.y, want.y, 1e-12);
    EXPECT_NEAR(core::angle_diff(got.theta, want.theta), 0, 1e-12);
  }
  // Straight backwards: the rotations are 0 and trans is negative, so rotation noise stays
  // small (alpha2 trans^2), not alpha1 * pi^2.
  const OdometryDelta back = OdometryDelta::between({0, 0, 0}, {-1, 0, 0}, 0.01);
  EXPECT_NEAR(back.rot1, 0, 1e-12);
  EXPECT_NEAR(back.trans, -1, 1e-12);
  EXPECT_NEAR(back.rot2, 0, 1e-12);
}

TEST(MotionModel, BackwardsMeanIsBehind) {
  MotionConfig c;
  const MotionModel m(c);
  const OdometryDelta u = OdometryDelta::between({0, 0, 0}, {-0.5, 0, 0}, 0.01);
  const Moments s = sample_moments(m, u, 100000, 5);
  EXPECT_NEAR(s.mx, -0.5, 0.01);
  EXPECT_NEAR(s.mt, 0.0, 0.01);
}

// motion.uncertain_short_direction: a translation shorter than its own standard deviation (with
// rot1 at 90 degrees) gets the rotation noise of |rot1|, |rot2| >= 90 degrees; longer ones keep
// Table 5.6 exactly.
TEST(MotionModel, UncertainShortDirectionWidensOnlyShortTranslations) {
  MotionConfig c;
  c.alpha1 = 0.05;
  c.alpha2 = 0.005;
  c.alpha3 = 0.03;
  c.alpha4 = 0.003;
  MotionConfig u = c;
  u.uncertain_short_direction = true;
  const MotionModel textbook(c), widened(u);
  const double q2 = (std::numbers::pi / 2) * (std::numbers::pi / 2);
  // Short: 3 cm, rot1 0.2, rot2 -0.1; sd of the translation with rot1 = 90 degrees is
  // sqrt(0.03 * 0.0009 + 0.003 * 2 * q2) = 0.122 m > 0.03 m.
  const OdometryDelta s{0.2, 0.03, -0.1};
  const auto ts = textbook.noise_for(s), ws = widened.noise_for(s);
  EXPECT_NEAR(ts.rot1_sd, std::sqrt(0.05 * 0.04 + 0.005 * 0.0009), 1e-12);
  EXPECT_NEAR(ws.rot1_sd, std::sqrt(0.05 * q2 + 0.005 * 0.0009), 1e-12);
  EXPECT_NEAR(ws.rot2_sd, std::sqrt(0.05 * q2 + 0.005 * 0.0009), 1e-12);
  EXPECT_NEAR(ws.trans_sd, std::sqrt(0.03 * 0.0009 + 0.003 * 2 * q2), 1e-12);
  // Long: 0.5 m is longer than its sd (0.15 m): unchanged.
  const OdometryDelta l{0.2, 0.5, -0.1};
  const auto tl = textbook.noise_for(l), wl = widened.noise_for(l);
  EXPECT_EQ(tl.rot1_sd, wl.rot1_sd);
  EXPECT_EQ(tl.trans_sd, wl.trans_sd);
  EXPECT_EQ(tl.rot2_sd, wl.rot2_sd);
  // Backwards (negative trans) is measured by its length.
  const OdometryDelta b{0.2, -0.03, -0.1};
  EXPECT_EQ(widened.noise_for(b).rot1_sd, ws.rot1_sd);
}

}  // namespace
}  // namespace floorcast::mcl
