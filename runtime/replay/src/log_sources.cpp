#include "floorcast/replay/log_sources.hpp"

#include "floorcast/core/error.hpp"

namespace floorcast::replay {

LogScanSource::LogScanSource(const logs::Log& log, std::size_t first, std::size_t end)
    : log_(log), next_(first), end_(end) {
  if (first > end || end > log.scans.size())
    core::fail("replay: scans [", first, ", ", end, ") are not within the log's ",
               log.scans.size());
}

bool LogScanSource::next(core::TimePoint, io::Scan& out) {
  if (next_ >= end_) return false;
  const logs::ScanRecord& s = log_.scans[next_];
  out.clear();
  out.stamp = s.stamp;
  out.sequence = std::uint32_t(next_);
  out.uniform = io::UniformBearings{s.angle_min_rad, s.angle_increment_rad};
  for (std::size_t i = 0; i < s.ranges.size(); ++i)
    out.push(float(core::wrap_angle(s.angle_min_rad + double(i) * s.angle_increment_rad)),
             s.ranges[i]);
  current_ = &s;
  ++next_;
  return true;
}

core::TimePoint LogClock::now() const {
  const logs::ScanRecord* s = scans_.current();
  return s ? s->stamp : core::TimePoint{};
}

io::BaseState LogOdometry::poll() {
  io::BaseState b;
  const logs::ScanRecord* s = scans_.current();
  if (!s) return b;
  b.stamp = s->stamp;
  b.odometry = s->odometry ? *s->odometry : logs::odometry_at(log_.odometry, s->stamp);
  b.valid = true;
  return b;
}

ReferenceOdometry::ReferenceOdometry(const LogScanSource& scans, const mcl::MotionConfig& noise,
                                     std::uint64_t seed)
    : scans_(scans), config_(noise), noise_(noise), rng_(seed) {}

io::BaseState ReferenceOdometry::poll() {
  io::BaseState b;
  const logs::ScanRecord* s = scans_.current();
  if (!s) return b;
  if (s != done_) {
    if (!s->reference)
      core::fail("replay: scan ", scans_.current_index(),
                 " has no reference pose to rebuild odometry from");
    if (previous_reference_) {
      // The reference increment applied to the synthetic odometry frame, then perturbed.
      const core::Pose2 ideal_step = previous_reference_->between(*s->reference);
      const core::Pose2 ideal = synthetic_.compose(ideal_step);
      const auto u =
          mcl::OdometryDelta::between(synthetic_, ideal, config_.min_translation_for_heading_m);
      synthetic_ = noise_.sample(synthetic_, u, noise_.noise_for(u), rng_);
    }
    previous_reference_ = s->reference;
    done_ = s;
  }
  b.stamp = s->stamp;
  b.odometry = synthetic_;
  b.valid = true;
  return b;
}

}  // namespace floorcast::replay
