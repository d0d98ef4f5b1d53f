#include "floorcast/mcl/beam_model.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>

#include "floorcast/core/error.hpp"

namespace floorcast::mcl {
namespace {

double normal_cdf(double x) { return 0.5 * std::erfc(-x / std::numbers::sqrt2); }

// log Phi(x), also where Phi(x) underflows: below x = -20 (Phi ~ 3e-89) by the asymptotic
// series of the Mills ratio, Phi(x) = phi(x) / -x * (1 - 1/x^2 + 3/x^4 - ...) (Abramowitz &
// Stegun 1964, 26.2.12), whose truncation error there is below 15/x^6 ~ 2e-7 relative.
double log_normal_cdf(double x) {
  if (x > -20.0) return std::log(normal_cdf(x));
  const double x2 = x * x;
  return -0.5 * x2 - std::log(-x) - 0.5 * std::log(2.0 * std::numbers::pi) +
         std::log1p(-1.0 / x2 + 3.0 / (x2 * x2));
}

bool valid_reading(float rf, const SensorConfig& c) {
  const double r = double(rf);
  return std::isfinite(r) && r > 0.0 && r >= c.min_range_m && r < c.max_range_m;
}
bool no_return(float rf, const SensorConfig& c) {
  const double r = double(rf);
  return !std::isfinite(r) || r <= 0.0 || r >= c.max_range_m;
}

}  // namespace

double p_hit(double z, double z_star, const SensorConfig& c) {
  if (z < 0 || z > c.max_range_m) return 0.0;
  const double s = c.sigma_hit_m;
  const double d = (z - z_star) / s;
  // eta = 1 / (Phi(b) - Phi(a)), the Gaussian's mass on [0, z_max]. Computed in log space:
  // where the table's expected range lies many sigma beyond the sensor's max range (a 20 m
  // table under a 12 m sensor), both Phi underflow to 0 and the direct formula gives
  // inf * 0 = NaN, which made whole clouds NaN on logs other than Intel (issue 14).
  const double b = (c.max_range_m - z_star) / s, a = -z_star / s;
  const double log_b = log_normal_cdf(b), log_a = log_normal_cdf(a);
  const double log_mass = log_b + std::log1p(-std::exp(log_a - log_b));
  return std::exp(-0.5 * d * d - log_mass) / (s * std::sqrt(2.0 * std::numbers::pi));
}

double p_short(double z, double z_star, const SensorConfig& c) {
  if (z < 0 || z > z_star || z_star <= 0) return 0.0;
  const double l = c.lambda_short_per_m;
  return l * std::exp(-l * z) / -std::expm1(-l * z_star);  // expm1: exact for small l z*
}

double p_max(double z, const SensorConfig& c) { return z >= c.max_range_m ? 1.0 : 0.0; }

double p_rand(double z, const SensorConfig& c) {
  return z >= 0 && z < c.max_range_m ? 1.0 / c.max_range_m : 0.0;
}

double beam_density(double z, double z_star, const SensorConfig& c) {
  return c.z_hit * p_hit(z, z_star, c) + c.z_short * p_short(z, z_star, c) + c.z_max * p_max(z, c) +
         c.z_rand * p_rand(z, c);
}

BeamLikelihoodTable::BeamLikelihoodTable(const SensorConfig& config, double table_max_range_m,
                                         double range_scale_m)
    : range_scale_m_(range_scale_m) {
  if (!(config.max_range_m > 0))
    core::fail("beam model: sensor.max_range_m = ", config.max_range_m,
               ": resolve it against the table first (MclConfig::for_table)");
  if (!(range_scale_m > 0) || !(table_max_range_m > 0))
    core::fail("beam model: ray table range scale ", range_scale_m, " / max range ",
               table_max_range_m, " must be > 0");
  const double max_raw = std::ceil(table_max_range_m / range_scale_m);
  for (shift_ = 0; shift_ < 16; ++shift_) {
    step_m_ = range_scale_m * double(1 << shift_);
    rows_ = int(std::floor(max_raw / double(1 << shift_))) + 1;
    cols_ = int(std::ceil(config.max_range_m / step_m_)) + 1;
    if (std::size_t(rows_) * std::size_t(cols_) <= kMaxEntries) break;
  }
  if (std::size_t(rows_) * std::size_t(cols_) > kMaxEntries)
    core::fail("beam model: likelihood table of ", rows_, " x ", cols_, " entries is too large");
  log_p_.resize(std::size_t(rows_) * std::size_t(cols_));
  min_log_p_ = std::numeric_limits<float>::max();
  for (int c = 0; c < cols_; ++c) {
    // The last column is the max reading itself, z = max_range exactly.
    const double z =
        c == cols_ - 1 ? config.max_range_m : std::min(z_of_col(c), config.max_range_m);
    for (int r = 0; r < rows_; ++r) {
      const double p = beam_density(z, z_star_of_row(r), config);
      // A floor, not a model change: with z_hit + z_rand > 0 every valid reading has p > 0;
      // only the max column can reach 0 (z_max = 0), and a sum of logs must stay finite.
      const float lp = float(std::log(std::max(p, std::numeric_limits<double>::min())));
      log_p_[std::size_t(c) * rows_ + r] = lp;
      if (c != cols_ - 1 || config.use_max_readings) min_log_p_ = std::min(min_log_p_, lp);
    }
  }
}

double BeamLikelihoodTable::z_star_of_row(int r) const {
  const double width = double(1 << shift_);
  return (double(r) * width + (width - 1.0) / 2.0) * range_scale_m_;
}

int BeamLikelihoodTable::col_of_reading(double z) const {
  const long c = std::lround(z / step_m_);
  return int(std::clamp(c, 0L, long(cols_ - 2)));
}

void select_beams(const ScanView& scan, const SensorConfig& c, SelectedBeams& out) {
  out.count = 0;
  const int n = int(scan.ranges.size());
  // Never more beams than readings: each reading is used at most once.
  const int k_count = std::min({c.beams, int(out.bearing_rad.size()), n});
  if (n == 0 || k_count == 0) return;
  const float* r = scan.ranges.data();
  // Targets in index space, spread evenly with a half-spacing margin at both ends of the scan.
  const double spacing = double(n) / k_count;
  const int radius = std::max(0, int(std::floor(spacing / 2.0)));
  for (int j = 0; j < k_count; ++j) {
    const double target = (j + 0.5) * spacing - 0.5;
    const int centre = std::clamp(int(std::lround(target)), 0, n - 1);
    int chosen = -1;
    for (int d = 0; d <= radius && chosen < 0; ++d) {
      // Of the two readings at index distance d, the one nearer the target bearing first.
      int a = centre - d, b = centre + d;
      if (std::abs(b - target) < std::abs(a - target)) std::swap(a, b);
      for (int i : {a, b}) {
        if (i >= 0 && i < n && valid_reading(r[i], c)) {
          chosen = i;
          break;
        }
      }
    }
    bool is_max = false;
    if (chosen < 0 && c.use_max_readings && no_return(r[centre], c)) {
      chosen = centre;
      is_max = true;
    }
    if (chosen < 0) continue;
    const int m = out.count++;
    out.bearing_rad[std::size_t(m)] =
        c.mount_yaw_rad + scan.angle_min_rad + chosen * scan.angle_increment_rad;
    out.range_m[std::size_t(m)] = is_max ? c.max_range_m : double(r[chosen]);
    out.is_max[std::size_t(m)] = is_max ? 1 : 0;
  }
}

CalibrationResult learn_intrinsic_parameters(std::span<const double> z,
                                             std::span<const double> z_star,
                                             const SensorConfig& initial, int max_iterations,
                                             double tolerance) {
  if (z.size() != z_star.size())
    core::fail("calibrate: ", z.size(), " readings but ", z_star.size(), " expected ranges");
  CalibrationResult res;
  SensorConfig c = initial;
  std::size_t n = 0;
  for (double zi : z)
    if (zi < c.max_range_m || c.use_max_readings) ++n;
  if (n < 10) core::fail("calibrate: ", n, " usable readings; need at least 10");
  res.readings = n;
  double previous = -std::numeric_limits<double>::infinity();
  std::vector<double> e_short_of(z.size(), 0.0);
  for (int it = 0; it < max_iterations; ++it) {
    double s_hit = 0, s_short = 0, s_max = 0, s_rand = 0, s_hit_d2 = 0, s_short_z = 0, ll = 0;
    for (std::size_t i = 0; i < z.size(); ++i) {
      const double zi = std::min(z[i], c.max_range_m), zs = z_star[i];
      if (z[i] >= c.max_range_m && !c.use_max_readings) continue;
      // E step. Table 6.2 writes eta = 1 / (p_hit + p_short + p_max + p_rand) without the
      // mixture weights; EM needs the weighted responsibilities, which is what is used here.
      const double ph = c.z_hit * p_hit(zi, zs, c), ps = c.z_short * p_short(zi, zs, c);
      const double pm = c.z_max * p_max(zi, c), pr = c.z_rand * p_rand(zi, c);
      const double total = ph + ps + pm + pr;
      if (!(total > 0)) continue;
      ll += std::log(total);
      const double e_hit = ph / total, e_short = ps / total;
      s_hit += e_hit;
      s_short += e_short;
      s_max += pm / total;
      s_rand += pr / total;
      s_hit_d2 += e_hit * (zi - zs) * (zi - zs);
      s_short_z += e_short * zi;
      e_short_of[i] = e_short;
    }
    const double norm = s_hit + s_short + s_max + s_rand;
    c.z_hit = s_hit / norm;
    c.z_short = s_short / norm;
    c.z_max = s_max / norm;
    c.z_rand = s_rand / norm;
    // Keep the densities proper: a component that vanished keeps a usable shape parameter.
    if (s_hit > 0) c.sigma_hit_m = std::max(std::sqrt(s_hit_d2 / s_hit), 1e-4);
    // lambda_short: Table 6.2's closed form sum(e_short) / sum(e_short z) is the estimate for an
    // untruncated exponential; p_short is truncated at z*, so solve the M step's stationarity
    // condition sum e_i (1/lambda - z_i - z*_i / (e^(lambda z*_i) - 1)) = 0 by Newton's method
    // from that closed form (the objective is concave in lambda).
    if (s_short_z > 0) {
      double lambda = s_short / s_short_z;
      for (int newton = 0; newton < 20; ++newton) {
        double f = 0, df = 0;
        for (std::size_t i = 0; i < z.size(); ++i) {
          const double e = e_short_of[i];
          if (e <= 0) continue;
          const double x = lambda * z_star[i], em1 = std::expm1(x);
          f += e * (1.0 / lambda - std::min(z[i], c.max_range_m) - z_star[i] / em1);
          df += e * (-1.0 / (lambda * lambda) + z_star[i] * z_star[i] * (em1 + 1) / (em1 * em1));
        }
        if (!(df < 0)) break;
        const double next = std::max(lambda - f / df, lambda / 10);
        const bool done = std::abs(next - lambda) < 1e-10 * lambda;
        lambda = next;
        if (done) break;
      }
      // A short component with no decay is a uniform one on [0, z*]; keep lambda in a range
      // where the density stays well conditioned (the Intel log drives it towards 0).
      c.lambda_short_per_m = std::clamp(lambda, 1e-3, 1e3);
    }
    res.iterations = it + 1;
    res.log_likelihood = ll;
    if (std::abs(ll - previous) <= tolerance * std::max(1.0, std::abs(ll))) break;
    previous = ll;
  }
  res.sensor = c;
  return res;
}

}  // namespace floorcast::mcl
