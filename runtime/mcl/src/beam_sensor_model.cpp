#include "floorcast/mcl/beam_sensor_model.hpp"

#include <cmath>
#include <cstdint>

namespace floorcast::mcl {
namespace {

SensorConfig global_sensor(SensorConfig c) {
  c.sigma_hit_m = c.global_sigma_hit_m;
  return c;
}

}  // namespace

BeamSensorModel::BeamSensorModel(const SensorConfig& config, const artifacts::RayTableView& table)
    : table_(table),
      mount_x_m_(config.mount_x_m),
      mount_y_m_(config.mount_y_m),
      lut_(config, table.max_range_m(), table.range_scale_m()),
      lut_global_(global_sensor(config), table.max_range_m(), table.range_scale_m()),
      column_(std::size_t(config.beams)),
      bins_(std::size_t(config.beams)) {}

void BeamSensorModel::prepare(const SelectedBeams& beams, bool global) {
  if (std::size_t(beams.count) > column_.size())
    core::fail("mcl: ", beams.count, " beams; the model was configured for ", column_.size());
  active_ = global ? &lut_global_ : &lut_;
  beams_ = beams.count;
  for (int j = 0; j < beams_; ++j) {
    const auto k = std::size_t(j);
    column_[k] = beams.is_max[k] ? active_->max_col() : active_->col_of_reading(beams.range_m[k]);
    bins_[k] = table_.bins_of_bearing(beams.bearing_rad[k]);
  }
}

int BeamSensorModel::weigh(const PoseArrays& poses, std::span<double> loglik) const {
  return table_.is_u16() ? weigh_runs<std::uint16_t>(poses, loglik)
                         : weigh_runs<std::uint8_t>(poses, loglik);
}

template <class T>
int BeamSensorModel::weigh_runs(const PoseArrays& poses, std::span<double> loglik) const {
  const int count = table_.angles().count();
  const double mx = mount_x_m_, my = mount_y_m_;
  const bool mounted = mx != 0.0 || my != 0.0;  // no sine and cosine per particle otherwise
  const int nb = beams_;
  const BeamLikelihoodTable& lut = *active_;
  const int shift = lut.shift();
  const std::uint32_t last_row = std::uint32_t(lut.rows() - 1);
  const double outside = nb * (double(lut.min_log_p()) - kOutsidePenaltyPerBeam);
  const float* columns[SensorConfig::kMaxBeams];  // nb <= kMaxBeams (MclConfig::validate)
  for (int j = 0; j < nb; ++j) columns[j] = lut.column(column_[std::size_t(j)]);
  const double* bins = bins_.data();
  int n_outside = 0;
  const std::size_t n = poses.size();
  const auto laser_cell = [&](std::size_t pi) {
    double lx = poses.x[pi], ly = poses.y[pi];
    if (mounted) {
      const double c = std::cos(poses.theta[pi]), s = std::sin(poses.theta[pi]);
      lx += c * mx - s * my;
      ly += s * mx + c * my;
    }
    return table_.cell_of(lx, ly);
  };
  // A building's table does not fit in the cache (Intel: 404 MiB): each particle's run is a
  // cache miss per line it reads, and the loop waited on them one particle at a time (629 us
  // CPU per update at 500 particles on the Intel log against 90 us on the benchmark's 23 MB
  // room). The cells of the next kAhead particles are computed ahead and their runs
  // prefetched, so that the misses of several particles overlap.
  constexpr std::size_t kAhead = 8;
  std::ptrdiff_t ring[kAhead];
  const std::size_t run_bytes = std::size_t(count) * sizeof(T);
  const auto prefetch = [&](std::ptrdiff_t cell) {
    if (cell < 0 || !table_.was_cast(std::size_t(cell))) return;
    const char* p = reinterpret_cast<const char*>(table_.cell_run<T>(std::size_t(cell)));
    for (std::size_t b = 0; b < run_bytes; b += 64) __builtin_prefetch(p + b);
  };
  for (std::size_t pi = 0; pi < kAhead && pi < n; ++pi) prefetch(ring[pi] = laser_cell(pi));
  for (std::size_t pi = 0; pi < n; ++pi) {
    const std::ptrdiff_t cell = ring[pi % kAhead];
    if (pi + kAhead < n) prefetch(ring[pi % kAhead] = laser_cell(pi + kAhead));
    double l = outside;
    if (cell >= 0 && table_.was_cast(std::size_t(cell))) {
      const T* run = table_.cell_run<T>(std::size_t(cell));
      const double base = table_.bin_base(poses.theta[pi]);
      float sum = 0.0f;
      for (int j = 0; j < nb; ++j) {
        int k = int(base + bins[j]);  // base + bins < 2 count
        if (k >= count) k -= count;
        std::uint32_t r = std::uint32_t(run[k]) >> shift;
        r = r < last_row ? r : last_row;
        sum += columns[j][r];
      }
      l = double(sum);
    } else {
      ++n_outside;
    }
    loglik[pi] = l;
  }
  return n_outside;
}

}  // namespace floorcast::mcl
