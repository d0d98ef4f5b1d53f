#include "floorcast/io/clock.hpp"

#include <thread>

#include "floorcast/core/error.hpp"

namespace floorcast::io {

SteadyClock::SteadyClock(double scale) : start_(std::chrono::steady_clock::now()), scale_(scale) {
  if (!(scale > 0.0) || scale > 1e6) core::fail("clock: time scale ", scale, " outside (0, 1e6]");
}

SteadyClock::SteadyClock(double scale, std::chrono::steady_clock::time_point epoch)
    : SteadyClock(scale) {
  start_ = epoch;
}

core::TimePoint SteadyClock::now() const {
  const auto real = std::chrono::steady_clock::now() - start_;
  return core::TimePoint(std::chrono::duration_cast<core::Duration>(
      std::chrono::duration<double, std::nano>(double(core::Duration(real).count()) * scale_)));
}

std::chrono::steady_clock::duration SteadyClock::real_duration(core::Duration robot_time) const {
  return std::chrono::duration_cast<std::chrono::steady_clock::duration>(
      std::chrono::duration<double, std::nano>(double(robot_time.count()) / scale_));
}

std::chrono::steady_clock::time_point SteadyClock::real_time_of(core::TimePoint t) const {
  return start_ + real_duration(t.time_since_epoch());
}

core::Duration real_wait(const Clock& clock, core::TimePoint deadline) {
  const core::Duration left = deadline - clock.now();
  if (left <= core::Duration::zero()) return core::Duration::zero();
  if (const auto* steady = dynamic_cast<const SteadyClock*>(&clock))
    return std::chrono::duration_cast<core::Duration>(steady->real_duration(left));
  return left;
}

void sleep_until(const Clock& clock, core::TimePoint t) {
  if (const auto* steady = dynamic_cast<const SteadyClock*>(&clock))
    std::this_thread::sleep_until(steady->real_time_of(t));
}

}  // namespace floorcast::io
