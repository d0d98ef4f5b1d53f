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
// The filter orchestrates; the parts live behind their own seams: the sensor model
// (SensorModel: BeamSensorModel, LikelihoodFieldModel), the recovery averages
// (RecoveryAverages), the estimate (ClusterEstimator) and the KLD sizing (KldSizer).
// Everything is allocated in the constructor for the largest particle count the configuration
// allows (particles.max_count with KLD); update() allocates nothing.
#include <Eigen/Core>
#include <cstdint>
#include <memory>
#include <span>
#include <vector>

#include "floorcast/artifacts/ray_table_view.hpp"
#include "floorcast/core/pose.hpp"
#include "floorcast/mcl/beam_model.hpp"
#include "floorcast/mcl/cluster_estimate.hpp"
#include "floorcast/mcl/config.hpp"
#include "floorcast/mcl/free_cell_sampler.hpp"
#include "floorcast/mcl/kld_sizer.hpp"
#include "floorcast/mcl/motion_model.hpp"
#include "floorcast/mcl/particle_set.hpp"
#include "floorcast/mcl/place_search.hpp"
#include "floorcast/mcl/recovery.hpp"
#include "floorcast/mcl/rng.hpp"
#include "floorcast/mcl/sensor_model.hpp"

namespace floorcast::mcl {

struct Estimate {
  core::Pose2 pose;                                      // mean of the best cluster
  Eigen::Matrix3d covariance = Eigen::Matrix3d::Zero();  // of the best cluster (x, y, theta)
  core::Pose2 mean;                                      // weighted mean of all particles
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

// What became of the scans update() was given (replay and the run loop report these).
struct UpdateCounts {
  std::size_t updated = 0;         // weighed and the estimate recomputed
  std::size_t gated = 0;           // too little motion since the last update: odometry only
  std::size_t no_usable_beam = 0;  // every reading was a no-return, too short or too long:
                                   // predicted, not weighed
  std::size_t weights_reset = 0;   // the weights were not finite (or all zero): reset uniform
};

class ParticleFilter {
 public:
  // The view's storage must outlive the filter. Throws on an invalid configuration or a table
  // without free cells.
  ParticleFilter(const MclConfig& config, const artifacts::RayTableView& table);
  ParticleFilter(const ParticleFilter&) = delete;
  ParticleFilter& operator=(const ParticleFilter&) = delete;

  // Global localization: uniform over the free (cast) cells, uniform heading. Draws
  // particles.max_count particles with KLD (the uniform belief needs them all), else count.
  void init_global();
  // Global localization from one scan (place_search.hpp): the same number of particles, in
  // global mode as after init_global(), drawn evenly around the search's best distinct lattice
  // poses (each a Gaussian of half the lattice stride and one table bin), instead of uniformly.
  // A scan with no usable beam, or a search that finds no pose, falls back to init_global().
  // Returns the hypotheses seeded (empty on the fallback), valid until the search runs again.
  std::span<const PlaceHypothesis> init_global(const ScanView& scan, PlaceSearch& search);
  // Initial pose: Gaussian with the given 3x3 covariance (x, y, theta), particles.count.
  void init_gaussian(const core::Pose2& mean, const Eigen::Matrix3d& covariance);
  // Sets particles (and normalised weights) directly, e.g. for tests. Size <= capacity.
  void set_particles(std::span<const core::Pose2> poses, std::span<const double> weights = {});

  // One scan with the odometry pose at its time. Returns estimate().updated.
  bool update(const core::Pose2& odometry, const ScanView& scan);

  // The steps of update(), for tests and benchmarks.
  void predict(const OdometryDelta& u);
  void correct(const ScanView& scan);  // weights by the selected beams, updates w_slow/w_fast
  void compute_estimate();
  bool resample_if_needed();  // returns whether it resampled
  void resample();            // unconditionally (KLD size, recovery injection)

  const Estimate& estimate() const { return estimate_; }
  int size() const { return particles_.size(); }
  int capacity() const { return particles_.capacity(); }
  const ParticleSet& particles() const { return particles_; }
  core::Pose2 particle(int i) const { return particles_.pose(i); }
  double weight(int i) const { return particles_.weight(i); }
  std::span<const double> weights() const { return particles_.weights(); }
  double w_slow() const { return recovery_.w_slow(); }
  double w_fast() const { return recovery_.w_fast(); }
  // Restart augmented MCL's averages from the next scan (RecoveryAverages::reset). After a
  // global localization the slow average still holds the uniform cloud's poor fit, so the lost
  // value would read 0 for hundreds of updates; the robot loop calls this when it accepts a
  // converged cloud, so that a later kidnap is measured against the tracking fit.
  void forget_recovery_history() { recovery_.reset(); }
  // Continue augmented MCL's averages from values read before (w_slow(), w_fast()): the robot
  // loop restores the tracking's averages from before a loss when it accepts the relocalized
  // cloud, so the lost value compares with a long history, not with the probation's first scan.
  void restore_recovery_history(double w_slow, double w_fast) { recovery_.restore(w_slow, w_fast); }
  const SelectedBeams& selected_beams() const { return beams_; }
  // The model that weighs the particles (prepared for the beams of the last correct()).
  const SensorModel& sensor_model() const { return *sensor_; }
  // True from init_global() until the best cluster has converged (estimate.converged_*): the
  // filter weighs with sensor.global_sigma_hit_m and global_likelihood_exponent meanwhile.
  bool global_mode() const { return global_mode_; }
  const MclConfig& config() const { return config_; }
  Rng& rng() { return rng_; }
  int injected_last_resample() const { return injected_; }
  const UpdateCounts& counts() const { return counts_; }

  // log p(z | x) of one pose for the beams selected by the last correct(): the sensor model's
  // own loop on a one-pose span.
  double measurement_log_likelihood(const core::Pose2& pose) const {
    return sensor_->log_likelihood(pose);
  }

 private:
  void start_fresh_cloud();
  core::Pose2 random_free_pose();
  void normalise_from_log();

  MclConfig config_;
  artifacts::RayTableView table_;
  MotionModel motion_;
  std::unique_ptr<SensorModel> sensor_;
  RecoveryAverages recovery_;
  ClusterEstimator clusters_;
  KldSizer kld_;
  bool global_mode_ = false;
  Rng rng_;
  ParticleSet particles_;
  ParticleSet resampled_;                    // the resampler's output, swapped in
  std::vector<double> log_weight_;           // per particle: log w + exponent * log p(z | x)
  std::vector<double> loglik_;               // per particle: log p(z | x) of the last scan
  std::vector<double> cdf_;                  // cumulative weights for the resampler
  std::vector<int> pick_;                    // the resampler's chosen particles
  std::vector<std::uint8_t> injected_flag_;  // 1: injected at the last resampling
  FreeCellSampler free_cells_;  // uniform draws over free space without a list of its cells
  SelectedBeams beams_;

  bool initialised_ = false;
  bool have_odometry_ = false;
  core::Pose2 last_odometry_;
  core::Pose2 updated_pose_;  // the estimate at the last update, which gated scans propagate
  long sensor_updates_ = 0;
  int injected_ = 0;
  int outside_count_ = 0;  // particles whose sensor was outside free space at the last correct()
  bool uniform_weights_ = false;  // all weights 1/n (just resampled): log w needs no log()
  Estimate estimate_;
  UpdateCounts counts_;
};

}  // namespace floorcast::mcl
