#include "floorcast/mcl/likelihood_field_model.hpp"

#include <cmath>

#include "floorcast/core/fast_math.hpp"

namespace floorcast::mcl {

LikelihoodFieldModel::LikelihoodFieldModel(const SensorConfig& config,
                                           const artifacts::RayTableView& table)
    : table_(table),
      field_(config, table),
      mount_x_m_(config.mount_x_m),
      mount_y_m_(config.mount_y_m),
      end_x_(std::size_t(config.beams)),
      end_y_(std::size_t(config.beams)) {}

void LikelihoodFieldModel::prepare(const SelectedBeams& beams, bool /*global*/) {
  if (std::size_t(beams.count) > end_x_.size())
    core::fail("mcl: ", beams.count, " beams; the model was configured for ", end_x_.size());
  beams_ = beams.count;
  for (int j = 0; j < beams_; ++j) {
    const auto k = std::size_t(j);
    const double z = beams.range_m[k];
    end_x_[k] = beams.is_max[k] ? 0.0 : z * std::cos(beams.bearing_rad[k]);
    end_y_[k] = beams.is_max[k] ? 0.0 : z * std::sin(beams.bearing_rad[k]);
  }
}

int LikelihoodFieldModel::weigh(const PoseArrays& poses, std::span<double> loglik) const {
  const core::GridGeometry& g = table_.geometry();
  const double inv_res = 1.0 / g.resolution_m();
  const double ox = g.origin_m().x, oy = g.origin_m().y;
  const int rows = g.rows(), cols = g.cols();
  const double mx = mount_x_m_, my = mount_y_m_;
  const int nb = beams_;
  const float out = field_.log_p_outside();
  const double outside = nb * (double(out) - kOutsidePenaltyPerBeam);
  int n_outside = 0;
  const std::size_t n = poses.size();
  for (std::size_t pi = 0; pi < n; ++pi) {
    const double c = std::cos(poses.theta[pi]), s = std::sin(poses.theta[pi]);
    const double lx = poses.x[pi] + c * mx - s * my, ly = poses.y[pi] + s * mx + c * my;
    const std::ptrdiff_t cell = table_.cell_of(lx, ly);
    if (cell < 0 || !table_.was_cast(std::size_t(cell))) {
      ++n_outside;
      loglik[pi] = outside;
      continue;
    }
    float sum = 0.0f;
    for (int j = 0; j < nb; ++j) {
      const double bx = end_x_[std::size_t(j)], by = end_y_[std::size_t(j)];
      if (bx == 0.0 && by == 0.0) continue;  // a max reading: skipped (Table 6.3)
      const double ex = lx + c * bx - s * by, ey = ly + s * bx + c * by;
      // Multiplications by 1/res here, divisions for the sensor's cell: as the model always
      // did (the Intel replay tracks are pinned byte for byte).
      const double fc = core::fast_floor((ex - ox) * inv_res),
                   fr = core::fast_floor((ey - oy) * inv_res);
      if (fr >= 0 && fr < rows && fc >= 0 && fc < cols)
        sum += field_.log_p(std::size_t(fr) * std::size_t(cols) + std::size_t(fc));
      else
        sum += out;
    }
    loglik[pi] = double(sum);
  }
  return n_outside;
}

}  // namespace floorcast::mcl
