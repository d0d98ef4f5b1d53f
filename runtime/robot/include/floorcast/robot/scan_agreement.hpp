#pragma once
// How a scan agrees with the map at one pose: the share of beams that reach *farther* than the
// map's nearest wall allows. A wall cannot be seen through, so a beam measured well beyond its
// expected range says the pose is wrong; a beam that ends short says nothing (a person, a chair,
// a door leaf: the unmapped things of a real building only ever shorten ranges). This is the
// absolute check of the pose that augmented MCL's lost value cannot give: that value compares the
// fit with the fit the filter is used to (w_fast / w_slow, Thrun et al. 2005, p. 258), so a
// cloud that started wrong, or was re-seeded wrong, reads 0 for as long as it stays wrong.
// (The same test is the "maximum range" and "short reading" asymmetry of the beam model, p. 129:
// the p_short branch only ever explains readings shorter than expected.)
#include <span>

#include "floorcast/core/pose.hpp"
#include "floorcast/core/range_source.hpp"
#include "floorcast/mcl/beam_model.hpp"

namespace floorcast::robot {

struct ScanAgreement {
  int usable = 0;   // beams with a return and a wall within the map's range to compare with
  int through = 0;  // ... measured beyond the expected range by more than the tolerance
  int outside = 0;  // beams whose LIDAR origin is outside the free space of the map (0 range)
  // through / usable, 1 when the LIDAR sits in a wall, 0 when nothing could be compared.
  double through_share() const;
};

// A passage of the module (a door, a lift's car door): what lies beyond it is another module's
// map or no map at all (the car), so beams whose expected path crosses it are not compared.
struct Opening {
  core::Vec2 a, b;
};

struct AgreementConfig {
  double mount_x_m = 0.0, mount_y_m = 0.0;  // the LIDAR in the robot frame (SensorConfig's)
  double max_range_m = 12.0;                // beams expected at or beyond this are not compared
  // A beam is "through" a wall when measured > expected + tolerance_m + tolerance_share *
  // expected: the table's 1 degree bins and 5 cm cells blur a range by a few centimetres head
  // on and by much more at grazing incidence, which the share threshold of the caller absorbs.
  double tolerance_m = 0.3;
  double tolerance_share = 0.05;
  std::span<const Opening> openings;  // the module's portals, in its map frame
  // The openings are widened by this at both ends, and a beam counts as crossing one when it
  // does within this beyond its expected end (a door closed by the map's wall line).
  double opening_margin_m = 0.3;
};

// `beams`: the filter's selected beams (bearings in the robot frame, mount yaw included;
// is_max marks no-returns used as max readings, which are skipped). Allocates nothing.
ScanAgreement scan_agreement(const core::RangeSource& map, const core::Pose2& pose,
                             const mcl::SelectedBeams& beams, const AgreementConfig& config);

}  // namespace floorcast::robot
