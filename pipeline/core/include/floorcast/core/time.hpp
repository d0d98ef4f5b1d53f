#pragma once
// Time on the robot's time line, typed (STYLE.md §3): a Duration is nanoseconds, a TimePoint is
// a point on the floorcast clock (monotonic, possibly scaled by the simulator's --time-scale;
// for a log, the log's own time stamps). The clock tag is floorcast's own, so a TimePoint cannot
// be mixed with std::chrono::steady_clock or system_clock readings by accident: converting
// between them is an explicit step (io::Clock).
#include <chrono>
#include <cstdint>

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

// Seconds as a double <-> Duration (rounded to the nearest nanosecond).
inline Duration seconds(double s) {
  return std::chrono::round<Duration>(std::chrono::duration<double>(s));
}
inline double to_seconds(Duration d) { return std::chrono::duration<double>(d).count(); }
// A log's or a device's time stamp in seconds since its epoch <-> TimePoint.
inline TimePoint time_at(double seconds_since_epoch) {
  return TimePoint(seconds(seconds_since_epoch));
}
inline double to_seconds(TimePoint t) { return to_seconds(t.time_since_epoch()); }

}  // namespace floorcast::core
