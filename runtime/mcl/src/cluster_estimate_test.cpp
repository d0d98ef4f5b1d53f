#include "floorcast/mcl/cluster_estimate.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <vector>

#include "floorcast/core/fast_math.hpp"
#include "floorcast/mcl/rng.hpp"

namespace floorcast::mcl {
namespace {

// The reference the estimator must agree with: the direct computation it replaced (a sine and
// cosine per particle, all 26 neighbours of every bin, the covariance about core::angle_diff).
ClusterSummary reference_estimate(const EstimateConfig& config, const ParticleSet& p) {
  const int n = p.size();
  const double inv_xy = 1.0 / config.cluster_xy_m;
  const int nt = std::max(1, int(std::ceil(2.0 * std::numbers::pi / config.cluster_theta_rad)));
  const double inv_theta = nt / (2.0 * std::numbers::pi);
  BinSet bins(n);
  core::UnionFind sets(0);
  std::vector<int> particle_bin(static_cast<std::size_t>(n)), ixs, iys, its;
  for (int i = 0; i < n; ++i) {
    const int ix = int(std::floor(p.x(i) * inv_xy)), iy = int(std::floor(p.y(i) * inv_xy));
    const int it = std::min(nt - 1, int(core::heading_0_2pi(p.theta(i)) * inv_theta));
    const int before = bins.size();
    const int b = bins.insert(BinSet::key(ix, iy, it));
    if (b == before) {
      ixs.push_back(ix);
      iys.push_back(iy);
      its.push_back(it);
      sets.add();
    }
    particle_bin[std::size_t(i)] = b;
  }
  const int nbins = bins.size();
  for (int b = 0; b < nbins; ++b)
    for (int dx = -1; dx <= 1; ++dx)
      for (int dy = -1; dy <= 1; ++dy)
        for (int dt = -1; dt <= 1; ++dt) {
          if (dx == 0 && dy == 0 && dt == 0) continue;
          const auto kb = std::size_t(b);
          const int o =
              bins.find(BinSet::key(ixs[kb] + dx, iys[kb] + dy, (its[kb] + dt + nt) % nt));
          if (o >= 0) sets.unite(b, o);
        }
  struct Sums {
    double w = 0, x = 0, y = 0, sin = 0, cos = 0;
  };
  std::vector<Sums> sums(static_cast<std::size_t>(nbins));
  Sums t;
  for (int i = 0; i < n; ++i) {
    const int r = sets.find(particle_bin[std::size_t(i)]);
    particle_bin[std::size_t(i)] = r;
    const double w = p.weight(i), sn = std::sin(p.theta(i)), cs = std::cos(p.theta(i));
    for (Sums* s : {&sums[std::size_t(r)], &t}) {
      s->w += w;
      s->x += w * p.x(i);
      s->y += w * p.y(i);
      s->sin += w * sn;
      s->cos += w * cs;
    }
  }
  int best = -1, clusters = 0;
  for (int b = 0; b < nbins; ++b)
    if (sets.is_root(b)) {
      ++clusters;
      if (best < 0 || sums[std::size_t(b)].w > sums[std::size_t(best)].w) best = b;
    }
  const Sums& sb = sums[std::size_t(best)];
  const core::Pose2 cm{sb.x / sb.w, sb.y / sb.w, std::atan2(sb.sin, sb.cos)};
  const core::Pose2 m{t.x / t.w, t.y / t.w, std::atan2(t.sin, t.cos)};
  Eigen::Matrix3d cc = Eigen::Matrix3d::Zero(), mc = Eigen::Matrix3d::Zero();
  for (int i = 0; i < n; ++i) {
    const double w = p.weight(i);
    const Eigen::Vector3d d(p.x(i) - m.x, p.y(i) - m.y, core::angle_diff(p.theta(i), m.theta));
    mc += w * d * d.transpose();
    if (particle_bin[std::size_t(i)] == best) {
      const Eigen::Vector3d e(p.x(i) - cm.x, p.y(i) - cm.y, core::angle_diff(p.theta(i), cm.theta));
      cc += w * e * e.transpose();
    }
  }
  ClusterSummary out;
  out.pose = cm;
  out.covariance = cc / sb.w;
  out.mean = m;
  out.mean_covariance = mc / t.w;
  out.clusters = clusters;
  out.best_cluster_weight = sb.w / t.w;
  return out;
}

ParticleSet cloud(const std::vector<core::Pose2>& poses, const std::vector<double>& weights) {
  ParticleSet p(int(poses.size()) + 5);
  p.resize(int(poses.size()));
  double s = 0;
  for (double w : weights) s += w;
  for (int i = 0; i < p.size(); ++i) {
    p.set_pose(i, poses[std::size_t(i)]);
    p.weight(i) = weights[std::size_t(i)] / s;
  }
  return p;
}

TEST(ClusterEstimator, TheHeavierOfTwoGroupsIsTheEstimate) {
  // Group A around (1, 1), 0.3 of the weight; group B around (5, 5), 0.7; 3 m apart.
  std::vector<core::Pose2> poses;
  std::vector<double> w;
  Rng rng(2);
  for (int i = 0; i < 40; ++i) {
    poses.push_back({1 + 0.05 * rng.normal(), 1 + 0.05 * rng.normal(), 0.1 * rng.normal()});
    w.push_back(0.3 / 40);
  }
  double bx = 0, by = 0;
  for (int i = 0; i < 60; ++i) {
    poses.push_back({5 + 0.05 * rng.normal(), 5 + 0.05 * rng.normal(), 1 + 0.1 * rng.normal()});
    w.push_back(0.7 / 60);
    bx += poses.back().x / 60;
    by += poses.back().y / 60;
  }
  const ParticleSet p = cloud(poses, w);
  ClusterEstimator est(EstimateConfig{}, p.capacity());
  const ClusterSummary s = est.estimate(p);
  EXPECT_EQ(s.clusters, 2);
  EXPECT_NEAR(s.best_cluster_weight, 0.7, 1e-12);
  EXPECT_NEAR(s.pose.x, bx, 1e-9);
  EXPECT_NEAR(s.pose.y, by, 1e-9);
  EXPECT_NEAR(s.pose.theta, 1.0, 0.05);
  EXPECT_NEAR(s.mean.x, 0.3 * 1 + 0.7 * 5, 0.05);
  EXPECT_LT(s.covariance(0, 0), 0.01);      // one group: tight
  EXPECT_GT(s.mean_covariance(0, 0), 1.0);  // both: about 0.21 * 4^2
  // Same input, same answer (the estimator keeps no state between calls).
  const ClusterSummary again = est.estimate(p);
  EXPECT_EQ(again.pose.x, s.pose.x);
  EXPECT_EQ(again.clusters, s.clusters);
}

TEST(ClusterEstimator, HeadingsWrapAroundPi) {
  // Headings on both sides of +-pi are one cluster, with a circular mean at pi.
  const double pi = std::numbers::pi;
  const ParticleSet p =
      cloud({{2, 2, pi - 0.05}, {2, 2, -pi + 0.05}, {2.01, 2, pi - 0.02}, {2, 2.01, -pi + 0.02}},
            {1, 1, 1, 1});
  ClusterEstimator est(EstimateConfig{}, p.capacity());
  const ClusterSummary s = est.estimate(p);
  EXPECT_EQ(s.clusters, 1);
  EXPECT_NEAR(std::abs(s.pose.theta), pi, 1e-9);
  EXPECT_NEAR(s.covariance(2, 2), (0.05 * 0.05 * 2 + 0.02 * 0.02 * 2) / 4, 1e-9);
}

TEST(ClusterEstimator, NeighbouringBinsJoinDistantOnesDoNot) {
  EstimateConfig c;
  c.cluster_xy_m = 0.5;
  // A chain of particles 0.4 m apart is one cluster; a gap of more than one bin splits it.
  std::vector<core::Pose2> poses;
  for (int i = 0; i < 6; ++i) poses.push_back({0.1 + 0.4 * i, 0.1, 0});
  poses.push_back({10, 0.1, 0});
  const ParticleSet p = cloud(poses, std::vector<double>(poses.size(), 1.0));
  ClusterEstimator est(c, p.capacity());
  const ClusterSummary s = est.estimate(p);
  EXPECT_EQ(s.clusters, 2);
  EXPECT_NEAR(s.best_cluster_weight, 6.0 / 7.0, 1e-12);
}

// The estimator against the reference on random clouds: tracking-like (one tight group, also
// astride +-pi), two groups, global (uniform over a building and all headings), with runs of
// copies as resampling leaves them, random weights, and heading bins from 360 to 1 degree wide.
// Stated tolerance: 1e-9 m and rad in the poses, 1e-9 times (1e-6 + the largest entry) in the
// covariances (a single pose's zero covariance comes out as 1e-31); the cluster count exactly.
TEST(ClusterEstimator, AgreesWithTheDirectComputation) {
  const double pi = std::numbers::pi;
  Rng rng(11);
  int cases = 0;
  for (double theta_bin : {0.5235987755982988, 0.2, 1.0, pi / 2, 2.5, 7.0})
    for (int kind = 0; kind < 4; ++kind)
      for (int n : {1, 7, 500, 3000}) {
        EstimateConfig c;
        c.cluster_theta_rad = theta_bin;
        ParticleSet p(n);
        p.resize(n);
        for (int i = 0; i < n;) {
          core::Pose2 q;
          if (kind == 0)
            q = {3 + 0.1 * rng.normal(), -2 + 0.1 * rng.normal(), 1 + 0.05 * rng.normal()};
          else if (kind == 1)
            q = {0.3 * rng.normal(), 0.3 * rng.normal(), core::wrap_angle(pi + 0.2 * rng.normal())};
          else if (kind == 2)
            q = rng.uniform() < 0.4 ? core::Pose2{1 + 0.2 * rng.normal(), 1, 0.3}
                                    : core::Pose2{9, 4 + 0.2 * rng.normal(), -2.0};
          else
            q = {rng.uniform(-20, 20), rng.uniform(-5, 35), rng.uniform(-pi, pi)};
          for (int copies = 1 + int(rng.below(4)); copies > 0 && i < n; --copies, ++i) {
            p.set_pose(i, q);
            p.weight(i) = 0.1 + rng.uniform();
          }
        }
        double s = 0;
        for (double w : p.weights()) s += w;
        for (double& w : p.weights()) w /= s;
        ClusterEstimator est(c, n);
        const ClusterSummary a = est.estimate(p), r = reference_estimate(c, p);
        SCOPED_TRACE(::testing::Message() << "bin " << theta_bin << " kind " << kind << " n " << n);
        EXPECT_EQ(a.clusters, r.clusters);
        EXPECT_NEAR(a.best_cluster_weight, r.best_cluster_weight, 1e-12);
        for (const auto& [u, v] : {std::pair{a.pose, r.pose}, std::pair{a.mean, r.mean}}) {
          EXPECT_NEAR(u.x, v.x, 1e-9);
          EXPECT_NEAR(u.y, v.y, 1e-9);
          EXPECT_NEAR(core::angle_diff(u.theta, v.theta), 0.0, 1e-9);
        }
        const double sc = 1e-6 + r.covariance.cwiseAbs().maxCoeff();
        const double sm = 1e-6 + r.mean_covariance.cwiseAbs().maxCoeff();
        EXPECT_LE((a.covariance - r.covariance).cwiseAbs().maxCoeff(), 1e-9 * sc);
        EXPECT_LE((a.mean_covariance - r.mean_covariance).cwiseAbs().maxCoeff(), 1e-9 * sm);
        ++cases;
      }
  EXPECT_EQ(cases, 96);
}

}  // namespace
}  // namespace floorcast::mcl
