#pragma once
// The beam model (Thrun et al. 2005, Table 6.1, p. 158) over a ray table: z* of a beam is the
// table's range at the sensor's cell and the beam's nearest angle bin, and log p(z | z*) comes
// from a precomputed BeamLikelihoodTable. Per particle: one cell lookup; per beam: one load of
// the cell's run and one of the likelihood column.
#include <vector>

#include "floorcast/artifacts/ray_table_view.hpp"
#include "floorcast/mcl/beam_model.hpp"
#include "floorcast/mcl/config.hpp"
#include "floorcast/mcl/sensor_model.hpp"

namespace floorcast::mcl {

class BeamSensorModel final : public SensorModel {
 public:
  // The view's storage must outlive the model.
  BeamSensorModel(const SensorConfig& config, const artifacts::RayTableView& table);

  void prepare(const SelectedBeams& beams, bool global) override;
  int weigh(const PoseArrays& poses, std::span<double> loglik) const override;

  // The likelihood table of the last prepare() (the tracking one before any).
  const BeamLikelihoodTable& likelihood_table() const { return *active_; }

 private:
  template <class T>
  int weigh_runs(const PoseArrays& poses, std::span<double> loglik) const;

  artifacts::RayTableView table_;
  double mount_x_m_, mount_y_m_;
  BeamLikelihoodTable lut_;
  BeamLikelihoodTable lut_global_;  // the same with sensor.global_sigma_hit_m
  const BeamLikelihoodTable* active_ = &lut_;
  int beams_ = 0;
  std::vector<int> column_;   // likelihood table column per selected beam
  std::vector<double> bins_;  // bearing in table bins, in [0, angle_count)
};

}  // namespace floorcast::mcl
