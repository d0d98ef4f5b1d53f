#include "floorcast/mcl/cluster_estimate.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>

#include "floorcast/core/fast_math.hpp"

namespace floorcast::mcl {

ClusterEstimator::ClusterEstimator(const EstimateConfig& config, int capacity)
    : inv_xy_(1.0 / config.cluster_xy_m),
      heading_bins_(std::max(1, int(std::ceil(2.0 * std::numbers::pi / config.cluster_theta_rad)))),
      inv_theta_(heading_bins_ / (2.0 * std::numbers::pi)),
      bins_(capacity),
      sets_(capacity),
      particle_bin_(std::size_t(capacity)),
      ix_(std::size_t(capacity)),
      iy_(std::size_t(capacity)),
      it_(std::size_t(capacity)),
      sums_(std::size_t(capacity)) {}

ClusterSummary ClusterEstimator::estimate(const ParticleSet& p) {
  const int n = p.size(), nt = heading_bins_;
  bins_.clear();
  sets_.reset(0);
  for (int i = 0; i < n; ++i) {
    const auto k = std::size_t(i);
    const int ix = int(core::fast_floor(p.x(i) * inv_xy_)),
              iy = int(core::fast_floor(p.y(i) * inv_xy_));
    const int it = std::min(nt - 1, int(core::heading_0_2pi(p.theta(i)) * inv_theta_));
    const int before = bins_.size();
    const int b = bins_.insert(BinSet::key(ix, iy, it));
    if (b == before) {
      ix_[std::size_t(b)] = ix;
      iy_[std::size_t(b)] = iy;
      it_[std::size_t(b)] = it;
      sets_.add();
    }
    particle_bin_[k] = b;
  }
  const int nbins = bins_.size();
  for (int b = 0; b < nbins; ++b)
    for (int dx = -1; dx <= 1; ++dx)
      for (int dy = -1; dy <= 1; ++dy)
        for (int dt = -1; dt <= 1; ++dt) {
          if (dx == 0 && dy == 0 && dt == 0) continue;
          const int jt = (it_[std::size_t(b)] + dt + nt) % nt;
          const int o =
              bins_.find(BinSet::key(ix_[std::size_t(b)] + dx, iy_[std::size_t(b)] + dy, jt));
          if (o >= 0) sets_.unite(b, o);
        }
  for (int b = 0; b < nbins; ++b) sums_[std::size_t(b)] = {0, 0, 0, 0, 0};
  double tw = 0, tx = 0, ty = 0, ts = 0, tc = 0;
  for (int i = 0; i < n; ++i) {
    const auto k = std::size_t(i);
    const int r = sets_.find(particle_bin_[k]);
    particle_bin_[k] = r;
    const double w = p.weight(i), x = p.x(i), y = p.y(i);
    const double sn = std::sin(p.theta(i)), cs = std::cos(p.theta(i));
    Sums& s = sums_[std::size_t(r)];
    s.w += w;
    s.x += w * x;
    s.y += w * y;
    s.sin += w * sn;
    s.cos += w * cs;
    tw += w;
    tx += w * x;
    ty += w * y;
    ts += w * sn;
    tc += w * cs;
  }
  int best = -1, clusters = 0;
  for (int b = 0; b < nbins; ++b)
    if (sets_.is_root(b)) {
      ++clusters;
      if (best < 0 || sums_[std::size_t(b)].w > sums_[std::size_t(best)].w) best = b;
    }
  const Sums& sb = sums_[std::size_t(best)];
  const core::Pose2 cm{sb.x / sb.w, sb.y / sb.w, std::atan2(sb.sin, sb.cos)};
  const core::Pose2 m{tx / tw, ty / tw, std::atan2(ts, tc)};
  Eigen::Matrix3d cc = Eigen::Matrix3d::Zero(), mc = Eigen::Matrix3d::Zero();
  for (int i = 0; i < n; ++i) {
    const double w = p.weight(i);
    const Eigen::Vector3d d(p.x(i) - m.x, p.y(i) - m.y, core::angle_diff(p.theta(i), m.theta));
    mc.noalias() += w * d * d.transpose();
    if (particle_bin_[std::size_t(i)] == best) {
      const Eigen::Vector3d dc(p.x(i) - cm.x, p.y(i) - cm.y,
                               core::angle_diff(p.theta(i), cm.theta));
      cc.noalias() += w * dc * dc.transpose();
    }
  }
  ClusterSummary out;
  out.pose = cm;
  out.covariance = cc / sb.w;
  out.mean = m;
  out.mean_covariance = mc / tw;
  out.clusters = clusters;
  out.best_cluster_weight = sb.w / tw;
  return out;
}

}  // namespace floorcast::mcl
