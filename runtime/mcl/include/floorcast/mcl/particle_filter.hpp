#pragma once
// Monte Carlo Localization (Thrun, Burgard & Fox 2005, Table 8.2, p. 252) over a ray table,
// with KLD-sampling (Fox 2003) and augmented MCL recovery (Table 8.3, p. 258).
//
// One update for a scan: gate on the odometry motion since the last update; move every
// particle by sample_motion_model_odometry; weight it by the beam model (or likelihood field)
// as a sum of log-likelihoods; track w_slow / w_fast; estimate (weighted mean, circular mean
// heading, covariance, best cluster); resample when N_eff is low, choosing the new size by the
// KLD bound and injecting uniform particles with probability max(0, 1 - w_fast / w_slow).
//
// Everything is allocated in the constructor for the largest particle count the configuration
// allows (particles.max_count with KLD); update() allocates nothing.
#include <Eigen/Core>
#include <cstdint>
#include <optional>
#include <span>
#include <vector>

#include "floorcast/core/pose.hpp"
#include "floorcast/mcl/beam_model.hpp"
#include "floorcast/mcl/config.hpp"
#include "floorcast/mcl/likelihood_field.hpp"
#include "floorcast/mcl/motion_model.hpp"
#include "floorcast/mcl/range_table.hpp"
#include "floorcast/mcl/resampling.hpp"
#include "floorcast/mcl/rng.hpp"

namespace floorcast::mcl {

struct Estimate {
  Pose2 pose;                                            // mean of the best cluster
  Eigen::Matrix3d covariance = Eigen::Matrix3d::Zero();  // of the best cluster (x, y, theta)
  Pose2 mean;                                            // weighted mean of all particles
  Eigen::Matrix3d mean_covariance = Eigen::Matrix3d::Zero();
  int clusters = 0;
  double best_cluster_weight = 0.0;  // share of the total weight in the best cluster
  double n_eff = 0.0;
  int particles = 0;
  // Health: max(0, 1 - w_fast / w_slow), the probability augmented MCL injects a random
  // particle; near 0 when the scans fit the map as well as they usually do, towards 1 when lost.
  double lost = 0.0;
  bool updated = false;  // false: the scan was gated out; pose is the last estimate + odometry
};

class ParticleFilter {
 public:
  // The view's storage must outlive the filter. Throws on an invalid configuration or a table
  // without free cells.
  ParticleFilter(const MclConfig& config, const RangeTableView& table);
  ParticleFilter(const ParticleFilter&) = delete;  // holds a pointer into itself
  ParticleFilter& operator=(const ParticleFilter&) = delete;

  // Global localization: uniform over the free (cast) cells, uniform heading. Draws
  // particles.max_count particles with KLD (the uniform belief needs them all), else count.
  void init_global();
  // Initial pose: Gaussian with the given 3x3 covariance (x, y, theta), particles.count.
  void init_gaussian(const Pose2& mean, const Eigen::Matrix3d& covariance);
  // Sets particles (and normalised weights) directly, e.g. for tests. Size <= capacity.
  void set_particles(std::span<const Pose2> poses, std::span<const double> weights = {});

  // One scan with the odometry pose at its time. Returns estimate().updated.
  bool update(const Pose2& odometry, const ScanView& scan);

  // The steps of update(), for tests and benchmarks.
  void predict(const OdometryDelta& u);
  void correct(const ScanView& scan);  // weights by the selected beams, updates w_slow/w_fast
  void compute_estimate();
  bool resample_if_needed();  // returns whether it resampled
  void resample();            // unconditionally (KLD size, recovery injection)

  const Estimate& estimate() const { return estimate_; }
  int size() const { return n_; }
  int capacity() const { return capacity_; }
  Pose2 particle(int i) const {
    return {x_[std::size_t(i)], y_[std::size_t(i)], t_[std::size_t(i)]};
  }
  double weight(int i) const { return w_[std::size_t(i)]; }
  std::span<const double> weights() const { return {w_.data(), std::size_t(n_)}; }
  double w_slow() const { return w_slow_; }
  double w_fast() const { return w_fast_; }
  const SelectedBeams& selected_beams() const { return beams_; }
  const BeamLikelihoodTable& beam_table() const { return *active_lut_; }
  // True from init_global() until the best cluster has converged (estimate.converged_*): the
  // filter weighs with sensor.global_sigma_hit_m and global_likelihood_exponent meanwhile.
  bool global_mode() const { return global_mode_; }
  const MclConfig& config() const { return config_; }
  Rng& rng() { return rng_; }
  int injected_last_resample() const { return injected_; }

  // log p(z | x) of one pose for the beams selected by the last correct() (the fast path,
  // exposed so tests can compare it with the formulas). Not const: it borrows particle 0's
  // buffers and restores them.
  double measurement_log_likelihood(const Pose2& pose);

 private:
  void start_fresh_cloud();
  template <class T>
  void weigh_beam_model(const T* ranges);
  void weigh_likelihood_field();
  Pose2 random_free_pose();
  void normalise_from_log();
  int kld_size(double offset);

  MclConfig config_;
  RangeTableView table_;
  MotionModel motion_;
  BeamLikelihoodTable lut_;
  BeamLikelihoodTable lut_global_;  // the same with sensor.global_sigma_hit_m
  const BeamLikelihoodTable* active_lut_ = &lut_;
  bool global_mode_ = false;
  std::optional<LikelihoodField> field_;
  Rng rng_;
  int capacity_;
  int n_ = 0;
  std::vector<double> x_, y_, t_, w_, logw_, loglik_;
  std::vector<double> x2_, y2_, t2_, cdf_;
  std::vector<int> pick_;
  std::vector<std::uint8_t> injected_flag_;  // 1: injected at the last resampling
  std::vector<std::uint32_t> free_cells_;
  SelectedBeams beams_;
  std::vector<int> beam_col_;              // likelihood table column per selected beam
  std::vector<double> beam_bins_;          // bearing in table bins, in [0, angle_count)
  std::vector<double> beam_ex_, beam_ey_;  // end point in the robot frame (likelihood field)
  BinSet kld_bins_;
  // Clustering.
  BinSet cluster_bins_;
  std::vector<int> particle_bin_, parent_;
  std::vector<int> bin_ix_, bin_iy_, bin_it_;
  std::vector<double> acc_w_, acc_x_, acc_y_, acc_s_, acc_c_;
  std::vector<double> acc_xx_, acc_xy_, acc_yy_, acc_xt_, acc_yt_, acc_tt_;

  double w_slow_ = 0.0, w_fast_ = 0.0;
  double last_w_avg_ = 0.0;
  bool initialised_ = false;
  bool have_odometry_ = false;
  Pose2 last_odometry_;
  Pose2 updated_pose_;  // the estimate at the last update, which gated scans propagate
  long sensor_updates_ = 0;
  int injected_ = 0;
  int outside_count_ = 0;
  bool uniform_weights_ =
      false;  // all weights 1/n (just resampled): log w needs no log()  // particles whose sensor
              // was outside free space at the last correct()
  Estimate estimate_;
};

}  // namespace floorcast::mcl
