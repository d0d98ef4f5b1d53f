#include "floorcast/mcl/particle_filter.hpp"

#include <Eigen/Cholesky>
#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>

#include "floorcast/core/error.hpp"
#include "floorcast/mcl/beam_sensor_model.hpp"
#include "floorcast/mcl/likelihood_field_model.hpp"
#include "floorcast/mcl/resampling.hpp"

namespace floorcast::mcl {
namespace {

std::unique_ptr<SensorModel> make_sensor_model(const SensorConfig& c,
                                               const artifacts::RayTableView& table) {
  if (c.model == SensorModelKind::LikelihoodField)
    return std::make_unique<LikelihoodFieldModel>(c, table);
  return std::make_unique<BeamSensorModel>(c, table);
}

}  // namespace

ParticleFilter::ParticleFilter(const MclConfig& config, const artifacts::RayTableView& table)
    : config_((config.validate(), config.for_table(table.max_range_m()))),
      table_(table),
      motion_(config.motion),
      sensor_(make_sensor_model(config_.sensor, table)),
      recovery_(config.recovery),
      clusters_(config.estimate, config.capacity()),
      kld_(config.particles, config.capacity()),
      rng_(config.seed),
      particles_(config.capacity()),
      resampled_(config.capacity()),
      log_weight_(std::size_t(config.capacity())),
      loglik_(std::size_t(config.capacity())),
      cdf_(std::size_t(config.capacity())),
      pick_(std::size_t(config.capacity())),
      injected_flag_(std::size_t(config.capacity()), 0),
      free_cells_(table_),
      beams_(config.sensor.beams) {
  if (free_cells_.count() == 0) core::fail("mcl: the ray table has no free (cast) cells");
}

core::Pose2 ParticleFilter::random_free_pose() {
  const core::GridGeometry& g = table_.geometry();
  const std::size_t cell = free_cells_.cell(rng_.below(free_cells_.count()));
  const core::Vec2 ll = g.cell_lower_left(g.cell_at(cell));
  const double res = g.resolution_m();
  return {ll.x + res * rng_.uniform(), ll.y + res * rng_.uniform(),
          rng_.uniform(-std::numbers::pi, std::numbers::pi)};
}

void ParticleFilter::init_global() {
  const int n = config_.capacity();
  particles_.resize(n);
  global_mode_ = true;
  for (int i = 0; i < n; ++i) {
    particles_.set_pose(i, random_free_pose());
    particles_.weight(i) = 1.0 / n;
  }
  start_fresh_cloud();
}

std::span<const PlaceHypothesis> ParticleFilter::init_global(const ScanView& scan,
                                                             PlaceSearch& search) {
  select_beams(scan, config_.sensor, beams_);
  if (beams_.count == 0) {
    init_global();
    return {};
  }
  const std::span<const PlaceHypothesis> seeds = search.run(table_, beams_, config_.sensor);
  if (seeds.empty()) {
    init_global();
    return {};
  }
  const int n = config_.capacity();
  const double res = table_.geometry().resolution_m();
  const double sxy = 0.5 * std::max(1.0, std::round(search.config().stride_m / res)) * res;
  const double sth = table_.angles().step_rad();
  particles_.resize(n);
  global_mode_ = true;
  for (int i = 0; i < n; ++i) {
    const core::Pose2& s = seeds[std::size_t(i) % seeds.size()].pose;
    particles_.set_pose(i, {s.x + sxy * rng_.normal(), s.y + sxy * rng_.normal(),
                            core::wrap_angle(s.theta + sth * rng_.normal())});
    particles_.weight(i) = 1.0 / n;
  }
  start_fresh_cloud();
  return seeds;
}

// After a (re)initialisation with uniform weights: forget odometry, recovery averages and
// injections, and publish the new cloud's estimate.
void ParticleFilter::start_fresh_cloud() {
  initialised_ = true;
  have_odometry_ = false;
  recovery_.reset();
  uniform_weights_ = true;
  std::fill(injected_flag_.begin(), injected_flag_.end(), std::uint8_t{0});
  compute_estimate();
}

void ParticleFilter::init_gaussian(const core::Pose2& mean, const Eigen::Matrix3d& cov) {
  if (!cov.allFinite() || (cov - cov.transpose()).cwiseAbs().maxCoeff() > 1e-12)
    core::fail("mcl: initial covariance must be finite and symmetric");
  Eigen::LLT<Eigen::Matrix3d> llt(cov);
  Eigen::Matrix3d l;
  if (llt.info() == Eigen::Success) {
    l = llt.matrixL();
  } else {
    // Positive semi-definite (e.g. a zero heading variance): the eigen decomposition's square root.
    Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> es(cov);
    if (es.eigenvalues().minCoeff() < -1e-12)
      core::fail("mcl: initial covariance is not positive semi-definite");
    l = es.eigenvectors() * es.eigenvalues().cwiseMax(0.0).cwiseSqrt().asDiagonal();
  }
  const int n = config_.particles.count;
  particles_.resize(n);
  global_mode_ = false;
  for (int i = 0; i < n; ++i) {
    const Eigen::Vector3d e(rng_.normal(), rng_.normal(), rng_.normal());
    const Eigen::Vector3d d = l * e;
    particles_.set_pose(i, {mean.x + d[0], mean.y + d[1], core::wrap_angle(mean.theta + d[2])});
    particles_.weight(i) = 1.0 / n;
  }
  start_fresh_cloud();
}

void ParticleFilter::set_particles(std::span<const core::Pose2> poses,
                                   std::span<const double> weights) {
  if (poses.empty() || int(poses.size()) > capacity())
    core::fail("mcl: ", poses.size(), " particles; expected 1..", capacity());
  if (!weights.empty() && weights.size() != poses.size())
    core::fail("mcl: ", weights.size(), " weights for ", poses.size(), " particles");
  const int n = int(poses.size());
  particles_.resize(n);
  global_mode_ = false;
  double s = 0;
  for (int i = 0; i < n; ++i) {
    const core::Pose2& p = poses[std::size_t(i)];
    particles_.set_pose(i, {p.x, p.y, core::wrap_angle(p.theta)});
    particles_.weight(i) = weights.empty() ? 1.0 : weights[std::size_t(i)];
    s += particles_.weight(i);
  }
  if (!(s > 0)) core::fail("mcl: weights sum to ", s);
  uniform_weights_ = false;
  std::fill(injected_flag_.begin(), injected_flag_.end(), std::uint8_t{0});
  for (int i = 0; i < n; ++i) particles_.weight(i) /= s;
  initialised_ = true;
  compute_estimate();
}

bool ParticleFilter::update(const core::Pose2& odometry, const ScanView& scan) {
  if (!initialised_) core::fail("mcl: update before init_global / init_gaussian");
  if (have_odometry_) {
    const OdometryDelta u = OdometryDelta::between(last_odometry_, odometry,
                                                   config_.motion.min_translation_for_heading_m);
    // The rotation as the motion model sees it, |rot1| + |rot2|, not the net heading change: a
    // few centimetres sideways decompose into rot1 ~ +-90 degrees and rot2 ~ -+90 degrees (the
    // LIDAR pose of a turn on the spot when it sits ahead of the wheel axis), which the model
    // perturbs with alpha1 rot^2 each. Gating such an increment on its net rotation of ~0 skipped
    // exactly the scans whose odometry is least certain and reported the pose with the full
    // odometry error (Intel log, synthetic odometry: 7 skipped scans carried 20-40 degrees).
    const double a = std::abs(u.rot1) + std::abs(u.rot2);
    if (std::abs(u.trans) < config_.gating.min_distance_m && a < config_.gating.min_angle_rad) {
      // Gated: report the last estimate moved by the odometry since the last update.
      estimate_.pose = updated_pose_.compose(last_odometry_.between(odometry));
      estimate_.updated = false;
      ++counts_.gated;
      return false;
    }
    predict(u);
  }
  last_odometry_ = odometry;
  have_odometry_ = true;
  correct(scan);
  compute_estimate();
  estimate_.updated = true;
  if (beams_.count == 0)
    ++counts_.no_usable_beam;
  else
    ++counts_.updated;
  updated_pose_ = estimate_.pose;
  if (global_mode_) {
    const auto& e = estimate_;
    const double sd = std::sqrt(std::max(e.covariance(0, 0), e.covariance(1, 1)));
    if (e.best_cluster_weight >= config_.estimate.converged_weight &&
        sd < config_.estimate.converged_sd_m)
      global_mode_ = false;  // converged: the tracking model from the next scan on
  }
  if (++sensor_updates_ % config_.resampling.interval == 0) resample_if_needed();
  return true;
}

void ParticleFilter::predict(const OdometryDelta& u) {
  const MotionModel::Noise noise = motion_.noise_for(u);
  for (int i = 0; i < particles_.size(); ++i)
    particles_.set_pose(i, motion_.sample(particles_.pose(i), u, noise, rng_));
}

void ParticleFilter::correct(const ScanView& scan) {
  select_beams(scan, config_.sensor, beams_);
  const int nb = beams_.count;
  outside_count_ = 0;
  if (nb == 0) return;  // nothing to weigh: the weights stay as they are
  const int n = particles_.size();
  const auto ns = std::size_t(n);
  sensor_->prepare(beams_, global_mode_);
  outside_count_ = sensor_->weigh(particles_.poses(), {loglik_.data(), ns});
  // Augmented MCL (Table 8.3): w_avg is the mean measurement likelihood.
  recovery_.observe(
      RecoveryAverages::mean_likelihood({loglik_.data(), ns}, {injected_flag_.data(), ns}, nb));
  const double exponent =
      global_mode_ ? config_.sensor.global_likelihood_exponent : config_.sensor.likelihood_exponent;
  if (uniform_weights_) {  // after resampling: log w is the same constant for all, drop it
    for (int i = 0; i < n; ++i) log_weight_[std::size_t(i)] = exponent * loglik_[std::size_t(i)];
  } else {
    for (int i = 0; i < n; ++i) {
      const auto k = std::size_t(i);
      log_weight_[k] = std::log(particles_.weight(i)) + exponent * loglik_[k];
    }
  }
  normalise_from_log();
  uniform_weights_ = false;
}

void ParticleFilter::normalise_from_log() {
  const int n = particles_.size();
  double mx = -std::numeric_limits<double>::infinity();
  for (int i = 0; i < n; ++i) mx = std::max(mx, log_weight_[std::size_t(i)]);
  double s = 0;  // log-sum-exp: the largest term is exp(0) = 1, so 1 <= s <= n
  if (std::isfinite(mx))
    for (int i = 0; i < n; ++i)
      s += (particles_.weight(i) = std::exp(log_weight_[std::size_t(i)] - mx));
  if (!(s >= 1.0) || !std::isfinite(s)) {
    // Every log weight -inf, or a NaN among them: no particle explains the scan in a way the
    // sum can carry. The sensor models floor every density, so this takes a defect upstream;
    // keep the cloud and weigh it uniformly rather than publish NaN (issue 14).
    for (int i = 0; i < n; ++i) particles_.weight(i) = 1.0 / n;
    ++counts_.weights_reset;
    return;
  }
  for (int i = 0; i < n; ++i) particles_.weight(i) /= s;
}

void ParticleFilter::compute_estimate() {
  Estimate& e = estimate_;
  e.particles = particles_.size();
  e.n_eff = effective_sample_size(weights());
  e.lost = recovery_.lost();
  const ClusterSummary c = clusters_.estimate(particles_);
  e.pose = c.pose;
  e.covariance = c.covariance;
  e.mean = c.mean;
  e.mean_covariance = c.mean_covariance;
  e.clusters = c.clusters;
  e.best_cluster_weight = c.best_cluster_weight;
  updated_pose_ = e.pose;
}

bool ParticleFilter::resample_if_needed() {
  // Also when most sensors sit in walls or off the map: those particles all score the same
  // penalty, so N_eff stays high although the cloud has left the free space.
  const int n = particles_.size();
  if (estimate_.n_eff >= config_.resampling.neff_fraction * n && 2 * outside_count_ <= n)
    return false;
  resample();
  return true;
}

void ParticleFilter::resample() {
  const int n = particles_.size();
  const std::span<const double> cdf(cdf_.data(), std::size_t(n));
  cumulative(weights(), {cdf_.data(), std::size_t(n)});
  const double offset = rng_.uniform();
  int n_out = n;
  if (config_.particles.kld) {
    n_out = config_.resampling.method == ResamplerKind::Systematic
                ? kld_.systematic_size(cdf, offset, particles_, pick_)
                : kld_.draw_multinomial(cdf, rng_, particles_, pick_);
  }
  // Augmented MCL: each slot is a random free pose with probability max(0, 1 - w_fast/w_slow).
  const double p_inject = recovery_.injection_probability();
  int n_random = 0;
  if (p_inject > 0)
    for (int m = 0; m < n_out; ++m) n_random += rng_.uniform() < p_inject ? 1 : 0;
  const int n_keep = n_out - n_random;
  if (n_keep > 0) {
    if (config_.resampling.method == ResamplerKind::Systematic) {
      systematic_select(cdf, n_keep, offset, pick_);
    } else if (!config_.particles.kld || n_random > 0) {
      multinomial_select(cdf, n_keep, rng_, pick_);
    }  // multinomial KLD without injection: pick_ already holds the n_out draws
  }
  resampled_.resize(n_out);
  for (int m = 0; m < n_keep; ++m) {
    resampled_.set_pose(m, particles_.pose(pick_[std::size_t(m)]));
    injected_flag_[std::size_t(m)] = 0;
  }
  for (int m = n_keep; m < n_out; ++m) {
    resampled_.set_pose(m, random_free_pose());
    injected_flag_[std::size_t(m)] = 1;
  }
  particles_.swap_poses(resampled_);
  particles_.resize(n_out);
  for (int m = 0; m < n_out; ++m) particles_.weight(m) = 1.0 / n_out;
  uniform_weights_ = true;
  // The averages are not reset after injecting (ROS AMCL resets both to 0, which silences
  // recovery for about 1 / alpha_slow updates): injection goes on while the scans fit worse
  // than they used to, as Table 8.3 has it.
  injected_ = n_random;
}

}  // namespace floorcast::mcl
