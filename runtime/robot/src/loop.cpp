#include "floorcast/robot/loop.hpp"

namespace floorcast::robot {

Loop::Loop(Parts parts, LoopConfig config)
    : parts_(parts), config_(config), scan_(config.max_beams) {}

void Loop::hold_still() {
  if (parts_.drive) parts_.drive->drive(io::DriveCommand::stop());
}

Cycle Loop::step() {
  ++stats_.cycles;
  const core::TimePoint deadline = parts_.clock.now() + config_.scan_timeout;
  if (!parts_.scans.next(deadline, scan_)) {
    ++stats_.no_scan;
    hold_still();
    return Cycle::NoScan;
  }
  ++stats_.scans;
  const io::BaseState base = parts_.base.poll();
  if (!base.valid) {
    ++stats_.no_odometry;
    hold_still();
    return Cycle::NoOdometry;
  }
  const auto t0 = std::chrono::steady_clock::now();
  const Estimate estimate = parts_.localizer.update(base.odometry, scan_);
  const auto t1 = std::chrono::steady_clock::now();
  if (estimate.updated) {
    ++stats_.updates;
    stats_.update_time += t1 - t0;
  }
  parts_.estimates.publish(estimate);
  hold_still();
  return Cycle::Localized;
}

}  // namespace floorcast::robot
