#pragma once
// Time on the robot's time line, typed (STYLE.md §3): a Duration is nanoseconds, a TimePoint is
// a point on the floorcast clock (monotonic, possibly scaled by the simulator's --time-scale;
// for a log, the log's own time stamps). The clock tag is floorcast's own, so a TimePoint cannot
// be mixed with std::chrono::steady_clock or system_clock readings by accident: converting
// between them is an explicit step (io::Clock).
#include <chrono>
#include <cmath>
#include <cstdint>

#include "floorcast/core/error.hpp"

namespace floorcast::core {

struct RobotClock {
  using rep = std::int64_t;
  using period = std::nano;
  using duration = std::chrono::nanoseconds;
  using time_point = std::chrono::time_point<RobotClock>;
  static constexpr bool is_steady = true;
};

using Duration = RobotClock::duration;
using TimePoint = RobotClock::time_point;

// The longest time span a Duration takes from seconds: int64 nanoseconds hold +-292 years, and
// this leaves room to add two (a time stamp plus a timeout). Unix time stamps (1.7e9 s in 2024)
// are well inside; 1e10 s (a digit too many in a log) or 1e300 s are refused.
inline constexpr double kMaxSeconds = 4e9;

// Seconds as a double <-> Duration (rounded to the nearest nanosecond). Throws
// floorcast::core::Error for a value that is not finite or beyond +-kMaxSeconds: converting it
// would overflow the nanosecond count (undefined behaviour, found by fuzzing the log readers).
inline Duration seconds(double s) {
  if (!(std::fabs(s) <= kMaxSeconds))
    fail("time ", s, " s is not finite or beyond +-", kMaxSeconds, " s (126 years)");
  return std::chrono::round<Duration>(std::chrono::duration<double>(s));
}
inline double to_seconds(Duration d) { return std::chrono::duration<double>(d).count(); }
// A log's or a device's time stamp in seconds since its epoch <-> TimePoint.
inline TimePoint time_at(double seconds_since_epoch) {
  return TimePoint(seconds(seconds_since_epoch));
}
inline double to_seconds(TimePoint t) { return to_seconds(t.time_since_epoch()); }

}  // namespace floorcast::core
