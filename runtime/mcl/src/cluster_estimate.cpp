#include "floorcast/mcl/cluster_estimate.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>

#include "floorcast/core/fast_math.hpp"

namespace floorcast::mcl {
namespace {

constexpr double kTwoPi = 2.0 * std::numbers::pi;

// sin and cos of |d| <= pi / 4 by their Taylor series to the d^13 / d^14 terms: the remainder
// is below (pi/4)^15 / 15! ~ 2e-14, and the loop over particles stays free of libm calls.
inline void small_sincos(double d, double& s, double& c) {
  const double d2 = d * d;
  s = d *
      (1 + d2 * (-1.0 / 6 +
                 d2 * (1.0 / 120 +
                       d2 * (-1.0 / 5040 + d2 * (1.0 / 362880 + d2 * (-1.0 / 39916800 +
                                                                      d2 * (1.0 / 6227020800)))))));
  c = 1 +
      d2 * (-1.0 / 2 +
            d2 * (1.0 / 24 + d2 * (-1.0 / 720 +
                                   d2 * (1.0 / 40320 + d2 * (-1.0 / 3628800 +
                                                             d2 * (1.0 / 479001600 +
                                                                   d2 * (-1.0 / 87178291200)))))));
}

// a - b wrapped to [-pi, pi) for a, b within [-pi, pi] (every particle's heading and every
// atan2): one conditional step instead of core::angle_diff's fmod.
inline double heading_diff(double a, double b) {
  double d = a - b;
  if (d >= std::numbers::pi)
    d -= kTwoPi;
  else if (d < -std::numbers::pi)
    d += kTwoPi;
  return (d >= -std::numbers::pi && d < std::numbers::pi) ? d : core::angle_diff(a, b);
}

// The 13 of the 26 neighbour offsets that are lexicographically after (0, 0, 0): a pair of
// neighbouring bins is found from the one of the two that comes first, so each pair is
// looked up once instead of twice.
struct Offset {
  int dx, dy, dt;
};
constexpr Offset kForward[13] = {{0, 0, 1},  {0, 1, -1}, {0, 1, 0},  {0, 1, 1}, {1, -1, -1},
                                 {1, -1, 0}, {1, -1, 1}, {1, 0, -1}, {1, 0, 0}, {1, 0, 1},
                                 {1, 1, -1}, {1, 1, 0},  {1, 1, 1}};

}  // namespace

ClusterEstimator::ClusterEstimator(const EstimateConfig& config, int capacity)
    : inv_xy_(1.0 / config.cluster_xy_m),
      heading_bins_(std::max(1, int(std::ceil(kTwoPi / config.cluster_theta_rad)))),
      inv_theta_(heading_bins_ / kTwoPi),
      bins_(capacity),
      sets_(capacity),
      particle_bin_(std::size_t(capacity)),
      ix_(std::size_t(capacity)),
      iy_(std::size_t(capacity)),
      it_(std::size_t(capacity)),
      root_(std::size_t(capacity)),
      bin_sums_(std::size_t(capacity)),
      sums_(std::size_t(capacity)),
      centre_sin_(std::size_t(heading_bins_)),
      centre_cos_(std::size_t(heading_bins_)) {
  for (int t = 0; t < heading_bins_; ++t) {
    const double c = (t + 0.5) / inv_theta_;
    centre_sin_[std::size_t(t)] = std::sin(c);
    centre_cos_[std::size_t(t)] = std::cos(c);
  }
}

// ROS AMCL's pf_cluster_stats in three passes: (1) each particle into its (x, y, heading) bin,
// with the bin's weighted sums; (2) bins joined with their neighbours into clusters, the bins'
// sums added per cluster; (3) the covariances about the means found. A heading enters the
// circular mean as its offset d from its bin's centre c: sin(c + d) = sin c cos d + cos c sin d,
// with sin c and cos c computed once per heading bin and sin d, cos d by a short series, so no
// particle costs a libm call. Resampling leaves copies of a particle next to each other, so a
// particle's bin is first compared with its predecessor's before the hash set is asked.
ClusterSummary ClusterEstimator::estimate(const ParticleSet& p) {
  const int n = p.size(), nt = heading_bins_;
  const double half_bin = 0.5 / inv_theta_;
  const bool series = nt >= 4;  // bin half-widths up to pi / 4
  bins_.clear();
  std::int64_t last_key = std::numeric_limits<std::int64_t>::min();
  int last_bin = -1;
  for (int i = 0; i < n; ++i) {
    const double x = p.x(i), y = p.y(i), theta = core::heading_0_2pi(p.theta(i));
    const int ix = int(core::fast_floor(x * inv_xy_)), iy = int(core::fast_floor(y * inv_xy_));
    const int it = std::min(nt - 1, int(theta * inv_theta_));
    const std::int64_t key = BinSet::key(ix, iy, it);
    int b = last_bin;
    if (key != last_key) {
      const int before = bins_.size();
      b = bins_.insert(key);
      if (b == before) {
        const auto kb = std::size_t(b);
        ix_[kb] = ix;
        iy_[kb] = iy;
        it_[kb] = it;
        bin_sums_[kb] = {0, 0, 0, 0, 0};
      }
      last_key = key;
      last_bin = b;
    }
    particle_bin_[std::size_t(i)] = b;
    const double d = theta - (it / inv_theta_ + half_bin);
    double sd, cd;
    if (series) {
      small_sincos(d, sd, cd);
    } else {
      sd = std::sin(d);
      cd = std::cos(d);
    }
    const double w = p.weight(i);
    Sums& s = bin_sums_[std::size_t(b)];
    s.w += w;
    s.x += w * x;
    s.y += w * y;
    s.sin += w * sd;  // about the bin's centre until pass 2
    s.cos += w * cd;
  }
  const int nbins = bins_.size();
  sets_.reset(nbins);
  for (int b = 0; b < nbins; ++b) {
    const auto kb = std::size_t(b);
    for (const Offset& o : kForward) {
      const int jt = (it_[kb] + o.dt + nt) % nt;
      const int other = bins_.find(BinSet::key(ix_[kb] + o.dx, iy_[kb] + o.dy, jt));
      if (other >= 0) sets_.unite(b, other);
    }
  }
  for (int b = 0; b < nbins; ++b) sums_[std::size_t(b)] = {0, 0, 0, 0, 0};
  Sums t{0, 0, 0, 0, 0};
  for (int b = 0; b < nbins; ++b) {
    const auto kb = std::size_t(b);
    const int r = sets_.find(b);
    root_[kb] = r;
    const Sums& s = bin_sums_[kb];
    const double sc = centre_sin_[std::size_t(it_[kb])], cc = centre_cos_[std::size_t(it_[kb])];
    const double ws = sc * s.cos + cc * s.sin, wc = cc * s.cos - sc * s.sin;
    Sums& c = sums_[std::size_t(r)];
    c.w += s.w;
    c.x += s.x;
    c.y += s.y;
    c.sin += ws;
    c.cos += wc;
    t.w += s.w;
    t.x += s.x;
    t.y += s.y;
    t.sin += ws;
    t.cos += wc;
  }
  // The heaviest cluster; on equal weights the one holding the lowest bin (the smallest root:
  // UnionFind keeps a set's smallest member as its root).
  int best = -1, clusters = 0;
  for (int b = 0; b < nbins; ++b)
    if (sets_.is_root(b)) {
      ++clusters;
      if (best < 0 || sums_[std::size_t(b)].w > sums_[std::size_t(best)].w) best = b;
    }
  const Sums& sb = sums_[std::size_t(best)];
  const core::Pose2 cm{sb.x / sb.w, sb.y / sb.w, std::atan2(sb.sin, sb.cos)};
  const core::Pose2 m{t.x / t.w, t.y / t.w, std::atan2(t.sin, t.cos)};
  // Upper triangles of the weighted scatter matrices: xx, xy, xt, yy, yt, tt.
  double mc[6] = {0, 0, 0, 0, 0, 0}, bc[6] = {0, 0, 0, 0, 0, 0};
  const auto scatter = [](double(&c)[6], double w, double dx, double dy, double dt) {
    const double wx = w * dx, wy = w * dy;
    c[0] += wx * dx;
    c[1] += wx * dy;
    c[2] += wx * dt;
    c[3] += wy * dy;
    c[4] += wy * dt;
    c[5] += w * dt * dt;
  };
  for (int i = 0; i < n; ++i) {
    const double w = p.weight(i), x = p.x(i), y = p.y(i), th = p.theta(i);
    scatter(mc, w, x - m.x, y - m.y, heading_diff(th, m.theta));
    if (root_[std::size_t(particle_bin_[std::size_t(i)])] == best)
      scatter(bc, w, x - cm.x, y - cm.y, heading_diff(th, cm.theta));
  }
  auto matrix = [](const double(&u)[6], double scale) {
    Eigen::Matrix3d a;
    a << u[0], u[1], u[2], u[1], u[3], u[4], u[2], u[4], u[5];
    return Eigen::Matrix3d(a * scale);
  };
  ClusterSummary out;
  out.pose = cm;
  out.covariance = matrix(bc, 1.0 / sb.w);
  out.mean = m;
  out.mean_covariance = matrix(mc, 1.0 / t.w);
  out.clusters = clusters;
  out.best_cluster_weight = sb.w / t.w;
  return out;
}

}  // namespace floorcast::mcl
