#pragma once
// The pose estimate of a particle cloud: the weighted mean of all particles and the mean of
// the heaviest cluster, where clusters are connected groups of occupied (x, y, heading) bins
// (26-neighbourhood, heading wraps), as ROS AMCL's pf_cluster_stats does. Headings are circular
// means (atan2 of the weighted mean unit vector). Sized for a capacity: estimate() allocates
// nothing. Agrees with the direct computation (a sine and cosine per particle, the covariance
// about angle_diff; kept in cluster_estimate_test.cpp as the reference) to rounding: 1e-12 in
// the means and covariances on the tests' clouds.
#include <Eigen/Core>
#include <vector>

#include "floorcast/core/pose.hpp"
#include "floorcast/core/union_find.hpp"
#include "floorcast/mcl/config.hpp"
#include "floorcast/mcl/particle_set.hpp"
#include "floorcast/mcl/resampling.hpp"

namespace floorcast::mcl {

struct ClusterSummary {
  core::Pose2 pose;                                      // mean of the best cluster
  Eigen::Matrix3d covariance = Eigen::Matrix3d::Zero();  // of the best cluster (x, y, theta)
  core::Pose2 mean;                                      // weighted mean of all particles
  Eigen::Matrix3d mean_covariance = Eigen::Matrix3d::Zero();
  int clusters = 0;
  double best_cluster_weight = 0.0;  // share of the total weight in the best cluster
};

class ClusterEstimator {
 public:
  ClusterEstimator(const EstimateConfig& config, int capacity);
  // For particles.size() >= 1 with positive total weight; size() <= capacity.
  ClusterSummary estimate(const ParticleSet& particles);

 private:
  struct Sums {
    double w, x, y, sin, cos;
  };
  double inv_xy_;
  int heading_bins_;
  double inv_theta_;
  BinSet bins_;
  core::UnionFind sets_;           // over the occupied bins
  std::vector<int> particle_bin_;  // per particle: its bin
  std::vector<int> ix_, iy_, it_;  // per bin: its integer coordinates
  std::vector<int> root_;          // per bin: its cluster (root bin)
  std::vector<Sums> bin_sums_;     // per bin; sin and cos about the heading bin's centre
  std::vector<Sums> sums_;         // per root bin
  std::vector<double> centre_sin_, centre_cos_;  // per heading bin
};

}  // namespace floorcast::mcl
