#include "floorcast/mcl/beam_model.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <vector>

#include "floorcast/mcl/rng.hpp"

namespace floorcast::mcl {
namespace {

double integrate(auto f, double a, double b, int n = 200000) {
  const double h = (b - a) / n;
  double s = 0;
  for (int i = 0; i < n; ++i) s += f(a + (i + 0.5) * h);
  return s * h;
}

TEST(BeamModel, DensitiesAreNormalised) {
  SensorConfig c;
  c.max_range_m = 12.0;  // resolved, as the filter does against its table
  for (double zs : {0.05, 1.0, 5.0, 11.9}) {
    EXPECT_NEAR(integrate([&](double z) { return p_hit(z, zs, c); }, 0, c.max_range_m), 1.0, 1e-6)
        << zs;
    EXPECT_NEAR(integrate([&](double z) { return p_short(z, zs, c); }, 0, zs), 1.0, 1e-6) << zs;
    EXPECT_NEAR(integrate([&](double z) { return p_rand(z, c); }, 0, c.max_range_m), 1.0, 1e-6);
    // The mixture without p_max integrates to z_hit + z_short + z_rand.
    EXPECT_NEAR(integrate([&](double z) { return beam_density(z, zs, c); }, 0, c.max_range_m), 1.0,
                5e-5);
  }
  EXPECT_EQ(p_short(2.0, 1.0, c), 0.0);  // beyond z*: not short
  EXPECT_EQ(p_hit(-0.1, 1.0, c), 0.0);
  EXPECT_EQ(p_max(c.max_range_m, c), 1.0);
  EXPECT_EQ(p_max(c.max_range_m - 1e-9, c), 0.0);
  // The truncated Gaussian's normaliser: at z* = 0 half of the Gaussian is cut away.
  EXPECT_NEAR(p_hit(0.0, 0.0, c), 2.0 / (c.sigma_hit_m * std::sqrt(2 * std::numbers::pi)), 1e-9);
}

// The expected range far beyond the sensor's range (a 20 m table, a 12 m sensor): the
// Gaussian's mass on [0, z_max] underflows, the density must not (it was NaN: issue 14).
TEST(BeamModel, HitDensityStaysFiniteAndNormalisedFarBeyondTheMaxRange) {
  SensorConfig c;
  c.max_range_m = 12.0;  // resolved, as the filter does against its table
  for (double zs : {12.5, 14.0, 20.0, 80.0}) {
    for (double z : {0.2, 6.0, 11.0, 11.99, 12.0}) {
      const double p = p_hit(z, zs, c);
      ASSERT_TRUE(std::isfinite(p)) << "z " << z << " z* " << zs;
      ASSERT_GE(p, 0.0);
      ASSERT_TRUE(std::isfinite(beam_density(z, zs, c)));
      ASSERT_GT(beam_density(z, zs, c), 0.0);
    }
    // Still a density on [0, z_max]: the truncated Gaussian piles up at z_max (an exponential
    // of rate (z* - z_max) / sigma^2 there), so integrate its last few centimetres finely.
    const double tail =
        std::min(c.max_range_m, 50.0 * c.sigma_hit_m * c.sigma_hit_m / (zs - c.max_range_m));
    EXPECT_NEAR(
        integrate([&](double z) { return p_hit(z, zs, c); }, c.max_range_m - tail, c.max_range_m),
        1.0, 1e-4)
        << zs;
  }
  // Where the direct formula is exact (the mass is not tiny), both agree.
  for (double zs : {0.0, 3.0, 11.9, 12.2}) {
    const double s = c.sigma_hit_m;
    const double mass = 0.5 * std::erfc(-(c.max_range_m - zs) / s / std::numbers::sqrt2) -
                        0.5 * std::erfc(zs / s / std::numbers::sqrt2);
    for (double z : {0.0, 2.9, 3.0, 11.95}) {
      const double d = (z - zs) / s;
      const double direct = std::exp(-0.5 * d * d) / (s * std::sqrt(2 * std::numbers::pi)) / mass;
      EXPECT_NEAR(p_hit(z, zs, c), direct, 1e-9 * std::max(1.0, direct)) << z << " " << zs;
    }
  }
}

// The precomputed table holds log(beam_density) at its lattice, for both encodings' scales.
TEST(BeamModel, TableMatchesFormulas) {
  for (const double scale : {0.001, 0.05}) {
    SensorConfig c;
    c.max_range_m = 12.0;  // resolved, as the filter does against its table
    c.use_max_readings = true;
    c.z_hit = 0.7;
    c.z_short = 0.1;
    c.z_max = 0.05;
    c.z_rand = 0.15;
    const BeamLikelihoodTable t(c, 12.0, scale);
    EXPECT_LE(std::size_t(t.rows()) * std::size_t(t.cols()), BeamLikelihoodTable::kMaxEntries);
    EXPECT_NEAR(t.step_m(), scale * (1 << t.shift()), 1e-15);
    if (scale == 0.05) {
      EXPECT_EQ(t.shift(), 0);
    }  // the ray table's own resolution when it fits
    for (int r = 0; r < t.rows(); r += 7)
      for (int col = 0; col < t.cols() - 1; col += 5) {
        const double want = std::log(beam_density(t.z_of_col(col), t.z_star_of_row(r), c));
        ASSERT_NEAR(t.log_p(r, col), want, 1e-5 * std::max(1.0, std::abs(want)))
            << "row " << r << " col " << col;
      }
    // The last column is the max reading: p_max contributes z_max.
    const double want_max = std::log(beam_density(c.max_range_m, 3.0, c));
    EXPECT_NEAR(t.log_p(t.row_of_raw(std::uint32_t(std::lround(3.0 / scale))), t.max_col()),
                want_max, 1e-3);
    EXPECT_GT(want_max, std::log(c.z_max) - 1e-9);
    // Readings map to the nearest lattice z, never to the max column.
    EXPECT_EQ(t.col_of_reading(11.999), t.cols() - 2);
    EXPECT_EQ(t.col_of_reading(0.0), 0);
  }
}

TEST(BeamModel, SelectsEvenlySpreadNearestValidBeams) {
  SensorConfig c;
  c.max_range_m = 12.0;  // resolved, as the filter does against its table
  c.beams = 36;
  std::vector<float> r(360, 2.0f);
  ScanView s{0.0, std::numbers::pi / 180, r};
  SelectedBeams b(36);
  select_beams(s, c, b);
  ASSERT_EQ(b.count, 36);
  for (int j = 0; j < 36; ++j)  // targets at index 10 j + 4.5: index 4 or 5 (nearest), every 10
    EXPECT_NEAR(b.bearing_rad[std::size_t(j)], (10 * j + 5) * std::numbers::pi / 180,
                0.6 * std::numbers::pi / 180);
  // Zeros (no return) and too-short readings are skipped in favour of the nearest valid one.
  std::fill(r.begin(), r.begin() + 10, 0.0f);
  r[3] = 3.0f;
  r[15] = 0.05f;  // below min_range
  r[14] = 0.0f;
  select_beams(s, c, b);
  ASSERT_EQ(b.count, 36);
  EXPECT_NEAR(b.bearing_rad[0], 3 * std::numbers::pi / 180, 1e-12);
  EXPECT_FLOAT_EQ(float(b.range_m[0]), 3.0f);
  EXPECT_TRUE(std::abs(b.bearing_rad[1] - 16 * std::numbers::pi / 180) < 1e-12 ||
              std::abs(b.bearing_rad[1] - 13 * std::numbers::pi / 180) < 1e-12);
  // A whole gap with no valid reading: the beam is dropped; with max readings on, it is a max.
  std::fill(r.begin(), r.begin() + 15, 0.0f);
  select_beams(s, c, b);
  EXPECT_EQ(b.count, 35);
  c.use_max_readings = true;
  select_beams(s, c, b);
  EXPECT_EQ(b.count, 36);
  EXPECT_EQ(b.is_max[0], 1);
  EXPECT_EQ(b.range_m[0], c.max_range_m);
  // The mounting yaw is added to every bearing; beyond max range counts as no return.
  c.use_max_readings = false;
  c.mount_yaw_rad = 0.5;
  r.assign(360, 20.0f);
  r[5] = 1.0f;
  select_beams(s, c, b);
  ASSERT_EQ(b.count, 1);
  EXPECT_NEAR(b.bearing_rad[0], 0.5 + 5 * std::numbers::pi / 180, 1e-12);
  // Fewer readings than beams: each reading at most once.
  std::vector<float> few(10, 1.0f);
  select_beams(ScanView{-1.0, 0.2, few}, c, b);
  EXPECT_EQ(b.count, 10);
}

// Calibration (Table 6.2) recovers the mixture it was given: readings drawn from p(z | z*).
TEST(BeamModel, LearnIntrinsicParametersRecoversTheMixture) {
  SensorConfig truth;
  truth.max_range_m = 12.0;
  truth.z_hit = 0.7;
  truth.z_short = 0.15;
  truth.z_max = 0.05;
  truth.z_rand = 0.1;
  truth.sigma_hit_m = 0.05;
  truth.lambda_short_per_m = 1.0;
  truth.use_max_readings = true;
  Rng rng(9);
  std::vector<double> z, zs;
  for (int i = 0; i < 60000; ++i) {
    const double star = rng.uniform(1.0, 8.0);
    const double u = rng.uniform();
    double v;
    if (u < truth.z_hit) {
      do v = star + truth.sigma_hit_m * rng.normal();
      while (v < 0 || v > truth.max_range_m);
    } else if (u < truth.z_hit + truth.z_short) {
      do v = -std::log(1 - rng.uniform()) / truth.lambda_short_per_m;
      while (v > star);
    } else if (u < truth.z_hit + truth.z_short + truth.z_max) {
      v = truth.max_range_m;
    } else {
      v = rng.uniform(0, truth.max_range_m);
    }
    z.push_back(v);
    zs.push_back(star);
  }
  SensorConfig start;
  start.max_range_m = 12.0;
  start.use_max_readings = true;
  start.z_hit = 0.25;
  start.z_short = 0.25;
  start.z_max = 0.25;
  start.z_rand = 0.25;
  start.sigma_hit_m = 0.3;
  start.lambda_short_per_m = 0.3;
  const auto res = learn_intrinsic_parameters(z, zs, start);
  EXPECT_NEAR(res.sensor.z_hit, truth.z_hit, 0.01);
  EXPECT_NEAR(res.sensor.z_short, truth.z_short, 0.01);
  EXPECT_NEAR(res.sensor.z_max, truth.z_max, 0.005);
  EXPECT_NEAR(res.sensor.z_rand, truth.z_rand, 0.01);
  EXPECT_NEAR(res.sensor.sigma_hit_m, truth.sigma_hit_m, 0.003);
  EXPECT_NEAR(res.sensor.lambda_short_per_m, truth.lambda_short_per_m, 0.1);
  EXPECT_NEAR(res.sensor.z_hit + res.sensor.z_short + res.sensor.z_max + res.sensor.z_rand, 1.0,
              1e-12);
}

}  // namespace
}  // namespace floorcast::mcl
