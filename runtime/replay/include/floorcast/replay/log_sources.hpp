#pragma once
// A log presented through the robot's seams (runtime/io), so that `floorcast replay` runs the
// robot loop (runtime/robot) itself: LogScanSource hands out the log's scans in order,
// LogClock reads the log's time, and a BaseSource gives the odometry that belongs to the scan
// handed out last — the log's own (LogOdometry) or one rebuilt from the reference poses
// (ReferenceOdometry).
//
// The scans keep their uniform spacing (io::Scan::uniform), so the localizer weighs exactly
// the angles and ranges the log holds; only the per-beam bearings (floats, the seam's
// contract) are derived from them. Nothing allocates per scan once the caller's io::Scan has
// room for the log's beam count.
#include <cstddef>

#include "floorcast/io/base.hpp"
#include "floorcast/io/clock.hpp"
#include "floorcast/io/scan.hpp"
#include "floorcast/logs/log.hpp"
#include "floorcast/mcl/config.hpp"
#include "floorcast/mcl/motion_model.hpp"
#include "floorcast/mcl/rng.hpp"

namespace floorcast::replay {

class LogScanSource final : public io::ScanSource {
 public:
  // Scans [first, end) of `log`, which must outlive the source. Throws unless first <= end <=
  // the log's scan count.
  LogScanSource(const logs::Log& log, std::size_t first, std::size_t end);

  // The next scan at once, whatever the deadline (a log never makes anyone wait); false from
  // the end of the range on. The scan's sequence is its index in the log.
  bool next(core::TimePoint deadline, io::Scan& out) override;

  // The scan handed out last, and its index in the log; null / `first` before the first.
  const logs::ScanRecord* current() const { return current_; }
  std::size_t current_index() const { return current_ ? next_ - 1 : next_; }

 private:
  const logs::Log& log_;
  std::size_t next_, end_;
  const logs::ScanRecord* current_ = nullptr;
};

// The log's time: the stamp of the scan handed out last (the epoch before the first).
class LogClock final : public io::Clock {
 public:
  explicit LogClock(const LogScanSource& scans) : scans_(scans) {}
  core::TimePoint now() const override;

 private:
  const LogScanSource& scans_;
};

// The log's odometry at the current scan: CARMEN's odometry pose stored with the scan, else
// the ODOM records interpolated at its stamp (logs::odometry_at). Invalid before the first
// scan. Hazards and battery are not presented (the fields stay at their defaults).
class LogOdometry final : public io::BaseSource {
 public:
  LogOdometry(const logs::Log& log, const LogScanSource& scans) : log_(log), scans_(scans) {}
  io::BaseState poll() override;

 private:
  const logs::Log& log_;
  const LogScanSource& scans_;
};

// Odometry synthesised from the reference poses: each scan's reference increment applied in a
// synthetic odometry frame (starting at 0, 0, 0), perturbed by the motion model's noise with
// its own seeded generator (STYLE.md §14). Evaluates a log's localization against its own
// reference with odometry of a known noise. Computed once per scan, in scan order; throws when
// a scan has no reference pose.
class ReferenceOdometry final : public io::BaseSource {
 public:
  ReferenceOdometry(const LogScanSource& scans, const mcl::MotionConfig& noise, std::uint64_t seed);
  io::BaseState poll() override;

 private:
  const LogScanSource& scans_;
  mcl::MotionConfig config_;
  mcl::MotionModel noise_;
  mcl::Rng rng_;
  core::Pose2 synthetic_{0, 0, 0};
  std::optional<core::Pose2> previous_reference_;
  const logs::ScanRecord* done_ = nullptr;  // the scan synthetic_ belongs to
};

}  // namespace floorcast::replay
