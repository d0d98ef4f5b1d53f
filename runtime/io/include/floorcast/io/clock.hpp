#pragma once
// Clock::now(), the seam every timed part of the runtime reads (DESIGN.md "Seams"). The robot
// loop, the drivers' watchdogs and the simulator all take a Clock, so a test can run them on a
// FakeClock it advances, and the simulator and the runtime can share one --time-scale.
#include <chrono>

#include "floorcast/core/time.hpp"

namespace floorcast::io {

class Clock {
 public:
  virtual ~Clock() = default;
  virtual core::TimePoint now() const = 0;
};

// The machine's monotonic clock, optionally running `scale` times faster than real time (the
// simulator's --time-scale; the epoch is the moment of construction, so times start near 0).
// real_duration() turns a span of robot time into the real time to wait for it.
class SteadyClock final : public Clock {
 public:
  explicit SteadyClock(double scale = 1.0);
  // Times counted from `epoch` instead: two processes given the same epoch and scale agree
  // on the time (floorcast-sim writes its epoch, `floorcast run --epoch-ns` takes it).
  SteadyClock(double scale, std::chrono::steady_clock::time_point epoch);
  core::TimePoint now() const override;
  double scale() const { return scale_; }
  std::chrono::steady_clock::duration real_duration(core::Duration robot_time) const;
  // The real steady_clock instant at which this clock reads `t`.
  std::chrono::steady_clock::time_point real_time_of(core::TimePoint t) const;

 private:
  std::chrono::steady_clock::time_point start_;
  double scale_;
};

// Sleeps until `clock` reads `t` (returns at once for a FakeClock: sleeping on it is the
// caller advancing it). Implemented for SteadyClock; other clocks return immediately.
void sleep_until(const Clock& clock, core::TimePoint t);

// The real time to wait for `clock` to reach `deadline`: scaled for a SteadyClock, robot time
// taken as real time for other clocks (so a FakeClock deadline still bounds a wait on a real
// socket); zero when it has passed.
core::Duration real_wait(const Clock& clock, core::TimePoint deadline);

}  // namespace floorcast::io
