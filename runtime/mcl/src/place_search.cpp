#include "floorcast/mcl/place_search.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include "floorcast/core/error.hpp"

namespace floorcast::mcl {
namespace {

double heading_gap(double a, double b) { return std::abs(core::wrap_angle(a - b)); }

}  // namespace

void PlaceSearchConfig::validate() const {
  if (!(stride_m > 0) || !std::isfinite(stride_m) || stride_m > 5.0)
    core::fail("place search: stride_m = ", stride_m, ": expected (0, 5] m");
  if (hypotheses < 1 || hypotheses > 10000)
    core::fail("place search: hypotheses = ", hypotheses, ": expected 1..10000");
  if (!(separation_m >= 0) || !std::isfinite(separation_m))
    core::fail("place search: separation_m = ", separation_m, ": expected >= 0 m");
  if (!(separation_rad >= 0) || !(separation_rad <= M_PI))
    core::fail("place search: separation = ", separation_rad, " rad: expected [0, pi]");
}

PlaceSearch::PlaceSearch(const PlaceSearchConfig& config) : config_(config) {
  config_.validate();
  kept_.reserve(std::size_t(config_.hypotheses));
}

double PlaceSearch::beam_log_likelihood(int j, double z_star_m) const {
  const long r = std::lround(z_star_m / kStepM);
  return log_p_[std::size_t(j) * std::size_t(rows_) +
                std::size_t(std::clamp(r, 0L, long(rows_ - 1)))];
}

std::span<const PlaceHypothesis> PlaceSearch::run(const artifacts::RayTableView& table,
                                                  const SelectedBeams& beams,
                                                  const SensorConfig& sensor) {
  const core::GridGeometry& g = table.geometry();
  const int n_theta = table.angles().count();
  const int nb = beams.count;
  kept_.clear();
  best_per_cell_.clear();
  scored_ = 0;
  if (nb == 0) return kept_;
  // Beam j's log-likelihood at every expected range of the lattice, as the filter's global
  // model has it (sigma_hit = global_sigma_hit_m; the same floor for a zero density).
  mount_x_ = sensor.mount_x_m;
  mount_y_ = sensor.mount_y_m;
  SensorConfig c = sensor;
  c.sigma_hit_m = sensor.global_sigma_hit_m;
  rows_ = int(std::ceil(table.max_range_m() / kStepM)) + 1;
  log_p_.resize(std::size_t(nb) * std::size_t(rows_));
  offset_.resize(std::size_t(nb));
  for (int j = 0; j < nb; ++j) {
    const double z = beams.is_max[std::size_t(j)] ? c.max_range_m : beams.range_m[std::size_t(j)];
    for (int r = 0; r < rows_; ++r) {
      const double p = beam_density(z, std::min(r * kStepM, table.max_range_m()), c);
      log_p_[std::size_t(j) * std::size_t(rows_) + std::size_t(r)] =
          float(std::log(std::max(p, std::numeric_limits<double>::min())));
    }
    offset_[std::size_t(j)] =
        int(table.bins_of_bearing(beams.bearing_rad[std::size_t(j)]) + 0.5) % n_theta;
  }
  row_.resize(2 * std::size_t(n_theta));
  score_.resize(std::size_t(n_theta));
  const int stride = std::max(1, int(std::lround(config_.stride_m / g.resolution_m())));
  const std::size_t lattice =
      std::size_t((g.rows() + stride - 1) / stride) * std::size_t((g.cols() + stride - 1) / stride);
  if (best_per_cell_.capacity() < 2 * lattice) best_per_cell_.reserve(2 * lattice);
  if (table.is_u16())
    score_cells<std::uint16_t>(table, stride, nb);
  else
    score_cells<std::uint8_t>(table, stride, nb);
  // Greedy non-maximum suppression, best first: a candidate is kept unless a kept one lies
  // within the separation in both position and heading (the neighbours of a peak score nearly
  // as well as the peak and would otherwise fill every slot).
  std::sort(best_per_cell_.begin(), best_per_cell_.end(),
            [](const PlaceHypothesis& a, const PlaceHypothesis& b) {
              return a.log_likelihood > b.log_likelihood;
            });
  const double sep2 = config_.separation_m * config_.separation_m;
  for (const PlaceHypothesis& h : best_per_cell_) {
    if (int(kept_.size()) >= config_.hypotheses) break;
    const bool near = std::any_of(kept_.begin(), kept_.end(), [&](const PlaceHypothesis& k) {
      const double dx = k.pose.x - h.pose.x, dy = k.pose.y - h.pose.y;
      return dx * dx + dy * dy < sep2 &&
             heading_gap(k.pose.theta, h.pose.theta) < config_.separation_rad;
    });
    if (!near) kept_.push_back(h);
  }
  return kept_;
}

// Every lattice cell (offset by half a stride so the lattice covers the map evenly): its run of
// expected ranges turned into lattice rows once (twice round, so heading + offset needs no
// modulo), then the sum over the beams for every heading bin. Two candidates per cell at most: the
// best heading, and the best one at least the separation away from it (a corridor looks alike
// facing either way).
template <class T>
void PlaceSearch::score_cells(const artifacts::RayTableView& table, int stride, int nb) {
  const core::GridGeometry& g = table.geometry();
  const core::AngleBins& bins = table.angles();
  const int n_theta = bins.count();
  const double to_row = table.range_scale_m() / kStepM;
  const std::int32_t last_row = rows_ - 1;
  // The second candidate's heading gap in whole bins (bins k apart differ by k steps).
  const int sep_bins = int(std::ceil(config_.separation_rad / bins.step_rad() - 1e-9));
  const float* lp = log_p_.data();
  const int* off = offset_.data();
  std::int32_t* row = row_.data();
  float* score = score_.data();
  for (int r = stride / 2; r < g.rows(); r += stride) {
    for (int cc = stride / 2; cc < g.cols(); cc += stride) {
      const std::size_t cell = std::size_t(r) * std::size_t(g.cols()) + std::size_t(cc);
      if (!table.was_cast(cell)) continue;
      const T* run = table.cell_run<T>(cell);
      for (int k = 0; k < n_theta; ++k) {
        const auto q = std::int32_t(double(run[k]) * to_row + 0.5);  // round half up: >= 0
        row[k] = row[k + n_theta] = std::min(q, last_row);
      }
      // Beam by beam over all headings: beam j's 2.4 KB of log-likelihoods and the cell's rows
      // stay in L1 while 360 headings add from them.
      std::fill(score, score + n_theta, 0.0f);
      for (int j = 0; j < nb; ++j) {
        const float* l = lp + std::size_t(j) * std::size_t(rows_);
        const std::int32_t* rj = row + off[j];
        for (int h = 0; h < n_theta; ++h) score[h] += l[rj[h]];
      }
      scored_ += std::size_t(n_theta);
      int k1 = 0;
      for (int k = 1; k < n_theta; ++k)
        if (score[k] > score[k1]) k1 = k;
      int k2 = -1;
      for (int k = 0; k < n_theta; ++k) {
        const int d = std::abs(k - k1);
        if (std::min(d, n_theta - d) >= sep_bins && (k2 < 0 || score[k] > score[k2])) k2 = k;
      }
      const double t1 = core::wrap_angle(bins.angle(k1));
      // The lattice holds the LIDAR; the robot stands behind it by the mount offset.
      const core::Vec2 p = g.cell_center({r, cc});
      const auto robot_at = [&](double t) {
        const double co = std::cos(t), si = std::sin(t);
        return core::Pose2{p.x - (co * mount_x_ - si * mount_y_),
                           p.y - (si * mount_x_ + co * mount_y_), t};
      };
      best_per_cell_.push_back({robot_at(t1), double(score[k1])});
      if (k2 >= 0)
        best_per_cell_.push_back({robot_at(core::wrap_angle(bins.angle(k2))), double(score[k2])});
    }
  }
}

}  // namespace floorcast::mcl
