#pragma once
// Physical plausibility: one rule per quantity, shared by every reader and every option, so a
// units slip (centimetres given as metres, a resolution of 1e-40 m, a bit flip in an origin) is
// refused where it enters with the same message everywhere (docs/reliability.md "Limits").
//
// A Quantity names its bounds and its unit; check() returns the value or throws
// floorcast::core::Error naming `what` (the option, file attribute or YAML key), the value, the
// valid range, and — when the value would be plausible in another unit — the likely slip.
#include <string_view>

namespace floorcast::core {

struct Quantity {
  std::string_view name;  // "cell size", "coordinate", ...: what the bound is about
  std::string_view unit;  // "m", "rad", "m/s", ...
  double min;             // inclusive
  double max;             // inclusive
  bool zero_allowed;      // 0 is valid besides [min, max] (e.g. "off" for an optional length)

  // `value` if it is finite and within [min, max] (or 0 when zero_allowed); throws otherwise.
  double check(double value, std::string_view what) const;
  bool contains(double value) const;
};

namespace limits {

// A grid cell or image pixel on the floor: 1 mm to 10 m.
inline constexpr Quantity kCellSize{"cell size", "m", 1e-3, 10.0, false};
// A map coordinate (origins, vertices, poses): |x| <= 100 km.
inline constexpr Quantity kCoordinate{"coordinate", "m", -1e5, 1e5, false};
// A range sensor's or ray table's maximum range: 1 cm to 1 km (LIDARs of indoor robots: 6-40 m).
inline constexpr Quantity kMaxRange{"maximum range", "m", 1e-2, 1e3, false};
// A length on the floor given as an option (erosion radius, clearance, gap to close, speck
// size, tolerance): 0 (off) or 0.1 mm to 1 km.
inline constexpr Quantity kFloorLength{"length", "m", 1e-4, 1e3, true};
// A time stamp of a log, track or device in seconds since its epoch: |t| <= 4e9 s (a
// core::TimePoint holds int64 nanoseconds, about +-292 years; Unix time reaches 4e9 in 2096).
inline constexpr Quantity kTimeStamp{"time stamp", "s", -4e9, 4e9, false};
// A heading or yaw typed as an option (poses, mounts): |theta| <= 2 pi rad, one turn either way.
// A bare number is in radians (docs/conventions.md); -20 is refused with the hint "-20deg".
inline constexpr Quantity kHeading{"heading", "rad", -6.283185307179586, 6.283185307179586, false};
// A heading's standard deviation: 0 (exact) to pi rad (a wrapped angle spreads no further).
inline constexpr Quantity kHeadingSigma{"heading deviation", "rad", 0.0, 3.141592653589793, false};
// A standard deviation or noise parameter: >= 0, and finite.
inline constexpr Quantity kNonNegative{"value", "", 0.0, 1e9, true};

}  // namespace limits
}  // namespace floorcast::core
