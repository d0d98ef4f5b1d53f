#include "floorcast/mcl/cluster_estimate.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <vector>

#include "floorcast/mcl/rng.hpp"

namespace floorcast::mcl {
namespace {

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

}  // namespace
}  // namespace floorcast::mcl
