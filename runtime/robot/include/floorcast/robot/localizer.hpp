#pragma once
// Localizer::update(odometry, scan) -> Estimate, the loop's seam to localization (DESIGN.md
// "Seams"). The robot loop sees this and nothing of the filter behind it: MclLocalizer
// (mcl_localizer.hpp) on the robot and in `floorcast replay`, fakes in tests.
#include <Eigen/Core>

#include "floorcast/core/pose.hpp"
#include "floorcast/core/time.hpp"
#include "floorcast/io/scan.hpp"

namespace floorcast::robot {

struct Estimate {
  core::TimePoint stamp;  // the scan's
  core::Pose2 pose;       // map frame (m, m, rad)
  // x, y, theta: m^2, m^2 and rad^2 on the diagonal.
  Eigen::Matrix3d covariance = Eigen::Matrix3d::Zero();
  double lost = 0.0;     // health in [0, 1]: towards 1 when the scans stop fitting the map
  bool updated = false;  // false: the scan was gated out and the pose only follows odometry
};

class Localizer {
 public:
  virtual ~Localizer() = default;
  // `odometry`: the base's dead-reckoned pose (odometry frame) at the time of `scan`.
  virtual Estimate update(const core::Pose2& odometry, const io::Scan& scan) = 0;
};

}  // namespace floorcast::robot
