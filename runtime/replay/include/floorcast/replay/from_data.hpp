#pragma once
// Settings a log and a table say for themselves (issue 14, "defaults from the data"): the LIDAR
// mount from the two poses a CARMEN scan carries, the scans' beam layout, and how well the
// scans agree with the table (a log replayed on another building's table agrees with almost
// nothing).
#include <cstddef>
#include <optional>
#include <string>
#include <vector>

#include "floorcast/artifacts/ray_table_view.hpp"
#include "floorcast/core/pose.hpp"
#include "floorcast/logs/log.hpp"
#include "floorcast/logs/track.hpp"
#include "floorcast/mcl/config.hpp"

namespace floorcast::replay {

// The laser pose relative to the robot pose, scan by scan (CARMEN FLASER: x y theta is the
// laser's, odom_x odom_y odom_theta the robot's; ROBOTLASER1 likewise). On a raw log the two
// differ by one rigid offset in the robot frame, the mount; where one of them was corrected
// (SLAM) the difference wanders, and nothing can be derived.
struct MountFromLog {
  // A rigid offset is accepted when every scan's lies within these of the median.
  static constexpr double kRigidPositionM = 0.01;
  static constexpr double kRigidHeadingRad = 0.5 * 3.14159265358979323846 / 180.0;
  // A configured mount this far from a derived one is reported (issue 14).
  static constexpr double kContradictPositionM = 0.02;
  static constexpr double kContradictHeadingRad = 3.14159265358979323846 / 180.0;

  std::size_t scans_with_both = 0;  // scans carrying both poses
  bool rigid = false;               // one offset explains all of them
  core::Pose2 offset;               // the median offset (robot frame): the mount when rigid
  double spread_position_m = 0.0;   // largest deviation from the median
  double spread_heading_rad = 0.0;
  // One line for the user: what was found and whether it was used.
  std::string describe() const;
};
MountFromLog derive_mount(const logs::Log& log);

// "configured mount (x, y, yaw) contradicts the log's ..." when a rigid derived offset and
// the configured mount differ by more than kContradict*; empty otherwise.
std::string mount_contradiction(const MountFromLog& m, const mcl::SensorConfig& configured);

// The scans' beam layout (readings, first bearing, spacing): one line for --print-config, and
// whether all scans share it.
struct BeamLayout {
  std::size_t scans = 0;
  std::size_t min_readings = 0, max_readings = 0;
  double angle_min_rad = 0.0, angle_increment_rad = 0.0;  // of the first scan
  bool uniform = true;                                    // every scan the same layout
  std::string describe() const;
};
BeamLayout beam_layout(const logs::Log& log);

// How many of the scans' readings agree with the table at the poses of `track` (one row per
// scan of log.scans[first_scan...]): a reading agrees when it lies within `tolerance_m` of the
// table's range at that pose and bearing. Over the first `window_scans` scans; a reading that
// is a no-return or beyond the table's range is not counted.
struct Agreement {
  // The share below which replay warns: on the shared logs over their own maps 80-90 % agree
  // with the default filter, on another building's table a few percent (docs/performance.md).
  static constexpr double kWarnBelow = 0.5;
  static constexpr std::size_t kWindowScans = 50;
  static constexpr double kToleranceM = 0.3;  // 3 sigma_hit of the default beam model

  std::size_t scans = 0;     // scans looked at
  std::size_t readings = 0;  // readings compared
  std::size_t agreeing = 0;
  double share() const { return readings ? double(agreeing) / double(readings) : 0.0; }
};
Agreement scan_agreement(const logs::Log& log, std::size_t first_scan,
                         const std::vector<logs::TrackRow>& track,
                         const artifacts::RayTableView& table, const mcl::SensorConfig& sensor,
                         std::size_t window_scans = Agreement::kWindowScans,
                         double tolerance_m = Agreement::kToleranceM);
// The warning replay prints, or empty when the share is at least kWarnBelow.
std::string agreement_warning(const Agreement& a);

}  // namespace floorcast::replay
