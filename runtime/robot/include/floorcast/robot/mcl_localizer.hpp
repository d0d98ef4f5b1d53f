#pragma once
// The Localizer seam over mcl::ParticleFilter (Thrun et al. 2005, Table 8.2, p. 252).
//
// The filter weighs uniformly spaced beams (mcl::ScanView: angle_min + i * increment); an
// io::Scan carries one bearing per beam. The conversion happens here, once per scan, into
// storage sized at construction:
// - a scan that states its spacing (io::Scan::uniform: logs, the simulator) is viewed as it
//   is — the exact doubles of its source and its ranges without a copy, so a replay through
//   the loop weighs exactly what the log holds;
// - a scan with irregular bearings (the RPLIDAR) is binned into `bins` bearings k * 360/bins
//   degrees: each bin takes the valid reading nearest its centre within half a bin, and is a
//   no-return (0) when none falls there.
#include <vector>

#include "floorcast/artifacts/ray_table_view.hpp"
#include "floorcast/mcl/config.hpp"
#include "floorcast/mcl/particle_filter.hpp"
#include "floorcast/robot/localizer.hpp"

namespace floorcast::robot {

class MclLocalizer final : public Localizer {
 public:
  // The table's storage must outlive the localizer. bins: the resolution irregular scans are
  // binned to (>= 1).
  MclLocalizer(const mcl::MclConfig& config, const artifacts::RayTableView& table, int bins = 360);

  // For the initialisation (init_global, init_gaussian) and inspection.
  mcl::ParticleFilter& filter() { return filter_; }

  Estimate update(const core::Pose2& odometry, const io::Scan& scan) override;

  // The uniform view of `scan` update() hands the filter (valid until the next call).
  mcl::ScanView view_of(const io::Scan& scan);

 private:
  mcl::ParticleFilter filter_;
  double bin_rad_;
  std::vector<float> binned_;  // range per bin
  std::vector<float> offset_;  // |bearing - bin centre| of the reading a bin holds
};

}  // namespace floorcast::robot
