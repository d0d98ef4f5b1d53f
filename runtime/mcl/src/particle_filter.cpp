#include "floorcast/mcl/particle_filter.hpp"

#include <Eigen/Cholesky>
#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>

#include "floorcast/core/error.hpp"

namespace floorcast::mcl {
namespace {

constexpr double kTwoPi = 2.0 * std::numbers::pi;

// How much worse than the worst in-map reading a beam scores when the sensor sits outside the
// free space (inside a wall, off the map): e^-10 per beam, so such particles lose every
// resampling without making the weights non-finite.
constexpr double kOutsidePenaltyPerBeam = 10.0;

// theta in [0, 2 pi); particles' headings are already in [-pi, pi), so no fmod in the hot loop.
double heading01(double theta) {
  if (theta >= 0 && theta < kTwoPi) return theta;
  if (theta < 0 && theta >= -kTwoPi) return theta + kTwoPi >= kTwoPi ? 0.0 : theta + kTwoPi;
  double t = std::fmod(theta, kTwoPi);
  if (t < 0) t += kTwoPi;
  return t >= kTwoPi ? 0.0 : t;
}

// floor() for the hot loops: the x86-64 baseline has no SSE4.1 round instruction, so
// std::floor is a libm call there. Exact for |v| < 2^31 (all grid indices).
inline double fast_floor(double v) {
  const double t = double(static_cast<long long>(v));
  return t > v ? t - 1.0 : t;
}

SensorConfig global_sensor(SensorConfig c) {
  c.sigma_hit_m = c.global_sigma_hit_m;
  return c;
}

int find_root(std::vector<int>& parent, int i) {
  while (parent[std::size_t(i)] != i) {
    parent[std::size_t(i)] = parent[std::size_t(parent[std::size_t(i)])];
    i = parent[std::size_t(i)];
  }
  return i;
}

}  // namespace

ParticleFilter::ParticleFilter(const MclConfig& config, const RangeTableView& table)
    : config_((config.validate(), config)),
      table_((table.validate(), table)),
      motion_(config.motion),
      lut_(config.sensor, table.max_range_m, table.range_scale_m),
      lut_global_(global_sensor(config.sensor), table.max_range_m, table.range_scale_m),
      rng_(config.seed),
      capacity_(config.capacity()),
      beams_(config.sensor.beams),
      kld_bins_(config.capacity()),
      cluster_bins_(config.capacity()) {
  if (config_.sensor.model == SensorModelKind::LikelihoodField)
    field_.emplace(config_.sensor, table_);
  const auto cap = std::size_t(capacity_);
  for (auto* v : {&x_, &y_, &t_, &w_, &logw_, &loglik_, &x2_, &y2_, &t2_, &cdf_}) v->resize(cap);
  pick_.resize(cap);
  injected_flag_.assign(cap, 0);
  particle_bin_.resize(cap);
  parent_.resize(cap);
  bin_ix_.resize(cap);
  bin_iy_.resize(cap);
  bin_it_.resize(cap);
  for (auto* v : {&acc_w_, &acc_x_, &acc_y_, &acc_s_, &acc_c_, &acc_xx_, &acc_xy_, &acc_yy_,
                  &acc_xt_, &acc_yt_, &acc_tt_})
    v->resize(cap);
  const auto k = std::size_t(config_.sensor.beams);
  beam_col_.resize(k);
  beam_bins_.resize(k);
  beam_ex_.resize(k);
  beam_ey_.resize(k);
  const std::size_t cells = table_.geometry.cell_count();
  for (std::size_t i = 0; i < cells; ++i)
    if (table_.free(i)) free_cells_.push_back(std::uint32_t(i));
  if (free_cells_.empty()) fail("mcl: the ray table has no free (cast) cells");
}

Pose2 ParticleFilter::random_free_pose() {
  const std::uint32_t cell = free_cells_[rng_.below(free_cells_.size())];
  const Vec2 ll = table_.geometry.cell_lower_left(table_.geometry.cell_at(cell));
  const double res = table_.geometry.resolution_m();
  return {ll.x + res * rng_.uniform(), ll.y + res * rng_.uniform(),
          rng_.uniform(-std::numbers::pi, std::numbers::pi)};
}

void ParticleFilter::init_global() {
  n_ = config_.particles.kld ? config_.particles.max_count : config_.particles.count;
  global_mode_ = true;
  active_lut_ = &lut_global_;
  for (int i = 0; i < n_; ++i) {
    const Pose2 p = random_free_pose();
    x_[std::size_t(i)] = p.x;
    y_[std::size_t(i)] = p.y;
    t_[std::size_t(i)] = p.theta;
    w_[std::size_t(i)] = 1.0 / n_;
  }
  start_fresh_cloud();
}

// After a (re)initialisation with uniform weights: forget odometry, recovery averages and
// injections, and publish the new cloud's estimate.
void ParticleFilter::start_fresh_cloud() {
  initialised_ = true;
  have_odometry_ = false;
  w_slow_ = w_fast_ = 0.0;
  uniform_weights_ = true;
  std::fill(injected_flag_.begin(), injected_flag_.end(), std::uint8_t{0});
  compute_estimate();
}

void ParticleFilter::init_gaussian(const Pose2& mean, const Eigen::Matrix3d& cov) {
  if (!cov.allFinite() || (cov - cov.transpose()).cwiseAbs().maxCoeff() > 1e-12)
    fail("mcl: initial covariance must be finite and symmetric");
  Eigen::LLT<Eigen::Matrix3d> llt(cov);
  Eigen::Matrix3d l;
  if (llt.info() == Eigen::Success) {
    l = llt.matrixL();
  } else {
    // Positive semi-definite (e.g. a zero heading variance): the eigen decomposition's square root.
    Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> es(cov);
    if (es.eigenvalues().minCoeff() < -1e-12)
      fail("mcl: initial covariance is not positive semi-definite");
    l = es.eigenvectors() * es.eigenvalues().cwiseMax(0.0).cwiseSqrt().asDiagonal();
  }
  n_ = config_.particles.count;
  global_mode_ = false;
  active_lut_ = &lut_;
  for (int i = 0; i < n_; ++i) {
    const Eigen::Vector3d e(rng_.normal(), rng_.normal(), rng_.normal());
    const Eigen::Vector3d d = l * e;
    x_[std::size_t(i)] = mean.x + d[0];
    y_[std::size_t(i)] = mean.y + d[1];
    t_[std::size_t(i)] = wrap_angle(mean.theta + d[2]);
    w_[std::size_t(i)] = 1.0 / n_;
  }
  start_fresh_cloud();
}

void ParticleFilter::set_particles(std::span<const Pose2> poses, std::span<const double> weights) {
  if (poses.empty() || int(poses.size()) > capacity_)
    fail("mcl: ", poses.size(), " particles; expected 1..", capacity_);
  if (!weights.empty() && weights.size() != poses.size())
    fail("mcl: ", weights.size(), " weights for ", poses.size(), " particles");
  n_ = int(poses.size());
  global_mode_ = false;
  active_lut_ = &lut_;
  double s = 0;
  for (int i = 0; i < n_; ++i) {
    x_[std::size_t(i)] = poses[std::size_t(i)].x;
    y_[std::size_t(i)] = poses[std::size_t(i)].y;
    t_[std::size_t(i)] = wrap_angle(poses[std::size_t(i)].theta);
    w_[std::size_t(i)] = weights.empty() ? 1.0 : weights[std::size_t(i)];
    s += w_[std::size_t(i)];
  }
  if (!(s > 0)) fail("mcl: weights sum to ", s);
  uniform_weights_ = false;
  std::fill(injected_flag_.begin(), injected_flag_.end(), std::uint8_t{0});
  for (int i = 0; i < n_; ++i) w_[std::size_t(i)] /= s;
  initialised_ = true;
  compute_estimate();
}

bool ParticleFilter::update(const Pose2& odometry, const ScanView& scan) {
  if (!initialised_) fail("mcl: update before init_global / init_gaussian");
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
      return false;
    }
    predict(u);
  }
  last_odometry_ = odometry;
  have_odometry_ = true;
  correct(scan);
  compute_estimate();
  estimate_.updated = true;
  updated_pose_ = estimate_.pose;
  if (global_mode_) {
    const auto& e = estimate_;
    const double sd = std::sqrt(std::max(e.covariance(0, 0), e.covariance(1, 1)));
    if (e.best_cluster_weight >= config_.estimate.converged_weight &&
        sd < config_.estimate.converged_sd_m) {
      global_mode_ = false;  // converged: the tracking model from the next scan on
      active_lut_ = &lut_;
    }
  }
  if (++sensor_updates_ % config_.resampling.interval == 0) resample_if_needed();
  return true;
}

void ParticleFilter::predict(const OdometryDelta& u) {
  const MotionModel::Noise noise = motion_.noise_for(u);
  for (int i = 0; i < n_; ++i) {
    const auto k = std::size_t(i);
    const Pose2 p = motion_.sample({x_[k], y_[k], t_[k]}, u, noise, rng_);
    x_[k] = p.x;
    y_[k] = p.y;
    t_[k] = p.theta;
  }
}

template <class T>
void ParticleFilter::weigh_beam_model(const T* ranges) {
  const GridGeometry& g = table_.geometry;
  const int count = table_.angles.count();
  const double inv_step = 1.0 / table_.angles.step_rad();
  const double res = g.resolution_m();
  const double ox = g.origin_m().x, oy = g.origin_m().y;
  const int rows = g.rows(), cols = g.cols();
  const double mx = config_.sensor.mount_x_m, my = config_.sensor.mount_y_m;
  const bool mounted = mx != 0.0 || my != 0.0;  // no sine and cosine per particle otherwise
  const int nb = beams_.count;
  const BeamLikelihoodTable& lut = *active_lut_;
  const int shift = lut.shift();
  const std::uint32_t last_row = std::uint32_t(lut.rows() - 1);
  const double outside = nb * (double(lut.min_log_p()) - kOutsidePenaltyPerBeam);
  const float* columns[3600];  // sensor.beams <= 3600 (validated)
  for (int j = 0; j < nb; ++j) columns[j] = lut.column(beam_col_[std::size_t(j)]);
  const double* bins = beam_bins_.data();
  for (int i = 0; i < n_; ++i) {
    const auto pi = std::size_t(i);
    double lx = x_[pi], ly = y_[pi];
    if (mounted) {
      const double c = std::cos(t_[pi]), s = std::sin(t_[pi]);
      lx += c * mx - s * my;
      ly += s * mx + c * my;
    }
    // Divisions, not multiplications by 1/res: the same cell as GridGeometry::cell_of for a
    // sensor exactly on a cell edge.
    const double fc = fast_floor((lx - ox) / res), fr = fast_floor((ly - oy) / res);
    double l = outside;
    ++outside_count_;  // undone below when the sensor is in free space
    if (fr >= 0 && fr < rows && fc >= 0 && fc < cols) {
      const std::size_t cell = std::size_t(fr) * std::size_t(cols) + std::size_t(fc);
      if (table_.cast_mask[cell]) {
        const T* run = ranges + cell * std::size_t(count);
        // Heading in bins, in [0, count); + 0.5 so that truncation rounds to the nearest bin.
        double base = heading01(t_[pi] - table_.angles.angle0_rad()) * inv_step + 0.5;
        if (base >= count) base -= count;
        float sum = 0.0f;
        for (int j = 0; j < nb; ++j) {
          int k = int(base + bins[j]);  // base + bins < 2 count
          if (k >= count) k -= count;
          std::uint32_t r = std::uint32_t(run[k]) >> shift;
          r = r < last_row ? r : last_row;
          sum += columns[j][r];
        }
        l = double(sum);
        --outside_count_;
      }
    }
    loglik_[pi] = l;
  }
}

void ParticleFilter::weigh_likelihood_field() {
  const GridGeometry& g = table_.geometry;
  const double inv_res = 1.0 / g.resolution_m();
  const double ox = g.origin_m().x, oy = g.origin_m().y;
  const int rows = g.rows(), cols = g.cols();
  const double mx = config_.sensor.mount_x_m, my = config_.sensor.mount_y_m;
  const int nb = beams_.count;
  const float out = field_->log_p_outside();
  const double outside = nb * (double(out) - kOutsidePenaltyPerBeam);
  for (int i = 0; i < n_; ++i) {
    const auto pi = std::size_t(i);
    const double c = std::cos(t_[pi]), s = std::sin(t_[pi]);
    const double lx = x_[pi] + c * mx - s * my, ly = y_[pi] + s * mx + c * my;
    {
      const double fc = fast_floor((lx - ox) / g.resolution_m()),
                   fr = fast_floor((ly - oy) / g.resolution_m());
      if (!(fr >= 0 && fr < rows && fc >= 0 && fc < cols) ||
          !table_.cast_mask[std::size_t(fr) * std::size_t(cols) + std::size_t(fc)]) {
        ++outside_count_;
        loglik_[pi] = outside;
        continue;
      }
    }
    float sum = 0.0f;
    for (int j = 0; j < nb; ++j) {
      const double bx = beam_ex_[std::size_t(j)], by = beam_ey_[std::size_t(j)];
      if (bx == 0.0 && by == 0.0) continue;  // a max reading: skipped (Table 6.3)
      const double ex = lx + c * bx - s * by, ey = ly + s * bx + c * by;
      const double fc = fast_floor((ex - ox) * inv_res), fr = fast_floor((ey - oy) * inv_res);
      if (fr >= 0 && fr < rows && fc >= 0 && fc < cols)
        sum += field_->log_p(std::size_t(fr) * std::size_t(cols) + std::size_t(fc));
      else
        sum += out;
    }
    loglik_[pi] = double(sum);
  }
}

void ParticleFilter::correct(const ScanView& scan) {
  select_beams(scan, config_.sensor, beams_);
  const int nb = beams_.count;
  outside_count_ = 0;
  if (nb == 0) return;  // nothing to weigh: the weights stay as they are
  const double inv_step = 1.0 / table_.angles.step_rad();
  for (int j = 0; j < nb; ++j) {
    const auto k = std::size_t(j);
    const double z = beams_.range_m[k];
    beam_col_[k] = beams_.is_max[k] ? active_lut_->max_col() : active_lut_->col_of_reading(z);
    beam_bins_[k] = heading01(beams_.bearing_rad[k]) * inv_step;
    if (beam_bins_[k] >= table_.angles.count()) beam_bins_[k] -= table_.angles.count();
    beam_ex_[k] = beams_.is_max[k] ? 0.0 : z * std::cos(beams_.bearing_rad[k]);
    beam_ey_[k] = beams_.is_max[k] ? 0.0 : z * std::sin(beams_.bearing_rad[k]);
  }
  if (field_) {
    weigh_likelihood_field();
  } else if (table_.u16) {
    weigh_beam_model(table_.u16);
  } else {
    weigh_beam_model(table_.u8);
  }
  // Augmented MCL (Table 8.3): w_avg is the mean measurement likelihood. It is taken per beam
  // (the geometric mean over the beams, exp(log p / K)) so that it stays in floating range for
  // any K and means the same for 36 or 360 beams.
  // Particles injected at the last resampling are left out: they are random poses that fit
  // badly by design, and counting them pulls w_avg down by the injected share, which raises
  // the injection rate, which pulls w_avg down further (the feedback that makes ROS AMCL
  // reset both averages after every injection).
  double w_avg = 0;
  int counted = 0;
  for (int i = 0; i < n_; ++i) {
    if (injected_flag_[std::size_t(i)]) continue;
    w_avg += std::exp(loglik_[std::size_t(i)] / nb);
    ++counted;
  }
  if (counted == 0) {
    for (int i = 0; i < n_; ++i) w_avg += std::exp(loglik_[std::size_t(i)] / nb);
    counted = n_;
  }
  w_avg /= counted;
  last_w_avg_ = w_avg;
  {
    if (w_slow_ == 0.0) {
      // Both averages start at the first measurement, not at 0 (Table 8.3 leaves this open;
      // starting at 0 makes w_fast / w_slow = alpha_fast / alpha_slow for the first hundreds
      // of updates, which disables recovery exactly when a bad start needs it).
      w_slow_ = w_fast_ = w_avg;
    } else {
      w_slow_ += config_.recovery.alpha_slow * (w_avg - w_slow_);
      w_fast_ += config_.recovery.alpha_fast * (w_avg - w_fast_);
    }
  }
  const double exponent =
      global_mode_ ? config_.sensor.global_likelihood_exponent : config_.sensor.likelihood_exponent;
  if (uniform_weights_) {  // after resampling: log w is the same constant for all, drop it
    for (int i = 0; i < n_; ++i) logw_[std::size_t(i)] = exponent * loglik_[std::size_t(i)];
  } else {
    for (int i = 0; i < n_; ++i) {
      const auto k = std::size_t(i);
      logw_[k] = std::log(w_[k]) + exponent * loglik_[k];
    }
  }
  normalise_from_log();
  uniform_weights_ = false;
}

void ParticleFilter::normalise_from_log() {
  double mx = -std::numeric_limits<double>::infinity();
  for (int i = 0; i < n_; ++i) mx = std::max(mx, logw_[std::size_t(i)]);
  double s = 0;
  for (int i = 0; i < n_; ++i) s += (w_[std::size_t(i)] = std::exp(logw_[std::size_t(i)] - mx));
  for (int i = 0; i < n_; ++i) w_[std::size_t(i)] /= s;
}

double ParticleFilter::measurement_log_likelihood(const Pose2& pose) {
  // The same arithmetic as the batch path, for one pose: particle 0's slots serve as scratch
  // and are restored (so the filter's state is unchanged).
  auto* self = this;
  const int saved_n = n_, saved_outside = outside_count_;
  const double sx = x_[0], sy = y_[0], st = t_[0], sl = loglik_[0];
  self->n_ = 1;
  self->x_[0] = pose.x;
  self->y_[0] = pose.y;
  self->t_[0] = pose.theta;
  if (field_) {
    self->weigh_likelihood_field();
  } else if (table_.u16) {
    self->weigh_beam_model(table_.u16);
  } else {
    self->weigh_beam_model(table_.u8);
  }
  const double l = loglik_[0];
  self->n_ = saved_n;
  self->x_[0] = sx;
  self->y_[0] = sy;
  self->t_[0] = st;
  self->loglik_[0] = sl;
  self->outside_count_ = saved_outside;
  return l;
}

void ParticleFilter::compute_estimate() {
  Estimate& e = estimate_;
  e.particles = n_;
  e.n_eff = effective_sample_size(weights());
  e.lost = w_slow_ > 0 ? std::max(0.0, 1.0 - w_fast_ / w_slow_) : 0.0;
  // Clusters: connected occupied bins (26-neighbourhood, heading wraps).
  const double inv_xy = 1.0 / config_.estimate.cluster_xy_m;
  const int nt = std::max(1, int(std::ceil(kTwoPi / config_.estimate.cluster_theta_rad)));
  const double inv_t = nt / kTwoPi;
  cluster_bins_.clear();
  for (int i = 0; i < n_; ++i) {
    const auto k = std::size_t(i);
    const int ix = int(fast_floor(x_[k] * inv_xy)), iy = int(fast_floor(y_[k] * inv_xy));
    const int it = std::min(nt - 1, int(heading01(t_[k]) * inv_t));
    const int before = cluster_bins_.size();
    const int b = cluster_bins_.insert(BinSet::key(ix, iy, it));
    if (b == before) {
      bin_ix_[std::size_t(b)] = ix;
      bin_iy_[std::size_t(b)] = iy;
      bin_it_[std::size_t(b)] = it;
      parent_[std::size_t(b)] = b;
    }
    particle_bin_[k] = b;
  }
  const int nbins = cluster_bins_.size();
  for (int b = 0; b < nbins; ++b)
    for (int dx = -1; dx <= 1; ++dx)
      for (int dy = -1; dy <= 1; ++dy)
        for (int dt = -1; dt <= 1; ++dt) {
          if (dx == 0 && dy == 0 && dt == 0) continue;
          const int jt = (bin_it_[std::size_t(b)] + dt + nt) % nt;
          const int o = cluster_bins_.find(
              BinSet::key(bin_ix_[std::size_t(b)] + dx, bin_iy_[std::size_t(b)] + dy, jt));
          if (o < 0) continue;
          const int ra = find_root(parent_, b), rb = find_root(parent_, o);
          if (ra != rb) parent_[std::size_t(std::max(ra, rb))] = std::min(ra, rb);
        }
  for (int b = 0; b < nbins; ++b) {
    const auto k = std::size_t(b);
    acc_w_[k] = acc_x_[k] = acc_y_[k] = acc_s_[k] = acc_c_[k] = 0;
    acc_xx_[k] = acc_xy_[k] = acc_yy_[k] = acc_xt_[k] = acc_yt_[k] = acc_tt_[k] = 0;
  }
  double tw = 0, tx = 0, ty = 0, ts = 0, tc = 0;
  for (int i = 0; i < n_; ++i) {
    const auto k = std::size_t(i);
    const auto r = std::size_t(find_root(parent_, particle_bin_[k]));
    particle_bin_[k] = int(r);
    const double w = w_[k];
    const double sn = std::sin(t_[k]), cs = std::cos(t_[k]);
    acc_w_[r] += w;
    acc_x_[r] += w * x_[k];
    acc_y_[r] += w * y_[k];
    acc_s_[r] += w * sn;
    acc_c_[r] += w * cs;
    tw += w;
    tx += w * x_[k];
    ty += w * y_[k];
    ts += w * sn;
    tc += w * cs;
  }
  int best = -1, clusters = 0;
  for (int b = 0; b < nbins; ++b)
    if (parent_[std::size_t(b)] == b) {
      ++clusters;
      if (best < 0 || acc_w_[std::size_t(b)] > acc_w_[std::size_t(best)]) best = b;
    }
  const auto bb = std::size_t(best);
  // Circular mean heading: atan2 of the weighted mean of unit vectors.
  const Pose2 cm{acc_x_[bb] / acc_w_[bb], acc_y_[bb] / acc_w_[bb],
                 std::atan2(acc_s_[bb], acc_c_[bb])};
  const Pose2 m{tx / tw, ty / tw, std::atan2(ts, tc)};
  Eigen::Matrix3d cc = Eigen::Matrix3d::Zero(), mc = Eigen::Matrix3d::Zero();
  for (int i = 0; i < n_; ++i) {
    const auto k = std::size_t(i);
    const double w = w_[k];
    const Eigen::Vector3d d(x_[k] - m.x, y_[k] - m.y, angle_diff(t_[k], m.theta));
    mc.noalias() += w * d * d.transpose();
    if (std::size_t(particle_bin_[k]) == bb) {
      const Eigen::Vector3d dc(x_[k] - cm.x, y_[k] - cm.y, angle_diff(t_[k], cm.theta));
      cc.noalias() += w * dc * dc.transpose();
    }
  }
  e.pose = cm;
  e.covariance = cc / acc_w_[bb];
  e.mean = m;
  e.mean_covariance = mc / tw;
  e.clusters = clusters;
  e.best_cluster_weight = acc_w_[bb] / tw;
  updated_pose_ = e.pose;
}

bool ParticleFilter::resample_if_needed() {
  // Also when most sensors sit in walls or off the map: those particles all score the same
  // penalty, so N_eff stays high although the cloud has left the free space.
  if (estimate_.n_eff >= config_.resampling.neff_fraction * n_ && 2 * outside_count_ <= n_)
    return false;
  resample();
  return true;
}

int ParticleFilter::kld_size(double offset) {
  // KLD-sampling with a systematic comb: the comb of size n picks particle i about n w_i
  // times, so the bins it occupies are known before copying anything. Start at min_count and
  // grow n to the bound for the bins the comb of that size occupies until it is met.
  const auto& pc = config_.particles;
  const double inv_xy = 1.0 / pc.kld_bin_xy_m, inv_t = 1.0 / pc.kld_bin_theta_rad;
  int n = pc.min_count;
  for (int iter = 0; iter < 32; ++iter) {
    systematic_select({cdf_.data(), std::size_t(n_)}, n, offset, pick_);
    kld_bins_.clear();
    int last = -1;
    for (int m = 0; m < n; ++m) {
      const int i = pick_[std::size_t(m)];
      if (i == last) continue;  // the comb visits particles in order: repeats are adjacent
      last = i;
      const auto k = std::size_t(i);
      kld_bins_.insert(BinSet::key(int(std::floor(x_[k] * inv_xy)), int(std::floor(y_[k] * inv_xy)),
                                   int(std::floor(heading01(t_[k]) * inv_t))));
    }
    const double bound = kld_particle_bound(kld_bins_.size(), pc.kld_epsilon, pc.kld_delta);
    const int need =
        int(std::min<double>(pc.max_count, std::max<double>(pc.min_count, std::ceil(bound))));
    if (need <= n) return n;
    n = need;
  }
  return n;
}

void ParticleFilter::resample() {
  cumulative(weights(), {cdf_.data(), std::size_t(n_)});
  const double offset = rng_.uniform();
  int n_out = n_;
  if (config_.particles.kld) {
    if (config_.resampling.method == ResamplerKind::Systematic) {
      n_out = kld_size(offset);
    } else {
      // Fox 2003, Table 1: draw until the sample count reaches the bound for the bins so far.
      const auto& pc = config_.particles;
      const double inv_xy = 1.0 / pc.kld_bin_xy_m, inv_t = 1.0 / pc.kld_bin_theta_rad;
      kld_bins_.clear();
      int m = 0;
      double bound = pc.min_count;
      while (m < pc.max_count && (m < pc.min_count || m < bound)) {
        multinomial_select({cdf_.data(), std::size_t(n_)}, 1, rng_,
                           std::span<int>(&pick_[std::size_t(m)], 1));
        const auto k = std::size_t(pick_[std::size_t(m)]);
        const int before = kld_bins_.size();
        kld_bins_.insert(BinSet::key(int(std::floor(x_[k] * inv_xy)),
                                     int(std::floor(y_[k] * inv_xy)),
                                     int(std::floor(heading01(t_[k]) * inv_t))));
        if (kld_bins_.size() != before)
          bound = kld_particle_bound(kld_bins_.size(), pc.kld_epsilon, pc.kld_delta);
        ++m;
      }
      n_out = m;
    }
  }
  // Augmented MCL: each slot is a random free pose with probability max(0, 1 - w_fast/w_slow).
  const double p_inject =
      config_.recovery.inject && w_slow_ > 0 ? std::max(0.0, 1.0 - w_fast_ / w_slow_) : 0.0;
  int n_random = 0;
  if (p_inject > 0)
    for (int m = 0; m < n_out; ++m) n_random += rng_.uniform() < p_inject ? 1 : 0;
  const int n_keep = n_out - n_random;
  if (n_keep > 0) {
    if (config_.resampling.method == ResamplerKind::Systematic) {
      systematic_select({cdf_.data(), std::size_t(n_)}, n_keep, offset, pick_);
    } else if (!config_.particles.kld || n_random > 0) {
      multinomial_select({cdf_.data(), std::size_t(n_)}, n_keep, rng_, pick_);
    }  // multinomial KLD without injection: pick_ already holds the n_out draws
  }
  for (int m = 0; m < n_keep; ++m) {
    const auto i = std::size_t(pick_[std::size_t(m)]);
    x2_[std::size_t(m)] = x_[i];
    y2_[std::size_t(m)] = y_[i];
    t2_[std::size_t(m)] = t_[i];
    injected_flag_[std::size_t(m)] = 0;
  }
  for (int m = n_keep; m < n_out; ++m) {
    const Pose2 p = random_free_pose();
    x2_[std::size_t(m)] = p.x;
    y2_[std::size_t(m)] = p.y;
    t2_[std::size_t(m)] = p.theta;
    injected_flag_[std::size_t(m)] = 1;
  }
  std::swap(x_, x2_);
  std::swap(y_, y2_);
  std::swap(t_, t2_);
  n_ = n_out;
  for (int m = 0; m < n_; ++m) w_[std::size_t(m)] = 1.0 / n_;
  uniform_weights_ = true;
  // The averages are not reset after injecting (ROS AMCL resets both to 0, which silences
  // recovery for about 1 / alpha_slow updates): injection goes on while the scans fit worse
  // than they used to, as Table 8.3 has it.
  injected_ = n_random;
}

}  // namespace floorcast::mcl
