#pragma once
// The likelihood field model (Thrun et al. 2005, Table 6.3, p. 172) as a SensorModel: each
// beam's end point, from the sensor's pose, is scored by the precomputed field at its cell;
// end points off the map score as the field's maximum distance, no-returns are skipped.
#include <vector>

#include "floorcast/artifacts/ray_table_view.hpp"
#include "floorcast/mcl/config.hpp"
#include "floorcast/mcl/likelihood_field.hpp"
#include "floorcast/mcl/sensor_model.hpp"

namespace floorcast::mcl {

class LikelihoodFieldModel final : public SensorModel {
 public:
  // Builds the field from the table's obstacles (LikelihoodField); the view's storage must
  // outlive the model.
  LikelihoodFieldModel(const SensorConfig& config, const artifacts::RayTableView& table);

  // `global` changes nothing here: the field keeps sigma_hit_m in global localization (only
  // the filter's likelihood exponent switches).
  void prepare(const SelectedBeams& beams, bool global) override;
  int weigh(const PoseArrays& poses, std::span<double> loglik) const override;

  const LikelihoodField& field() const { return field_; }

 private:
  artifacts::RayTableView table_;
  LikelihoodField field_;
  double mount_x_m_, mount_y_m_;
  int beams_ = 0;
  std::vector<double> end_x_, end_y_;  // beam end point in the robot frame; (0, 0): no-return
};

}  // namespace floorcast::mcl
