#include "floorcast/lidar/scan_assembler.hpp"

#include <utility>

#include "floorcast/core/error.hpp"

namespace floorcast::lidar {

ScanAssembler::ScanAssembler(std::size_t max_beams)
    : max_beams_(max_beams), building_(max_beams), completed_(max_beams) {
  if (max_beams == 0 || max_beams > 65535)
    core::fail("RPLIDAR scan assembler: max_beams ", max_beams, " (expected 1..65535)");
}

bool ScanAssembler::add(const Node& n) {
  bool closed = false;
  // A start flag closes the revolution only where the angle wraps (the last node near 360
  // degrees, the new one near 0): a misaligned read can decode a bogus node whose S bit is set,
  // and that must not cut a revolution in two. More than three quarters of a turn back is a
  // wrap (a real one is within a few degrees of a full turn at any A1 speed).
  const bool wraps = !synced_ || overflow_ || building_.size() == 0 ||
                     int(last_angle_q6_) - int(n.angle_q6) > int(kFullTurnQ6) * 3 / 4;
  if (n.start && !wraps) ++spurious_starts_;
  // A wrap without a start flag: the start node itself was broken; close there all the same,
  // rather than run two revolutions into one.
  const bool implicit = !n.start && synced_ && !overflow_ && building_.size() > 0 && wraps;
  if (implicit) ++implicit_starts_;
  if ((n.start && wraps) || implicit) {
    if (synced_ && !overflow_ && building_.size() > 0) {
      std::swap(building_, completed_);
      ++revolutions_;
      closed = true;
    } else if (overflow_) {
      ++dropped_;
    }
    building_.clear();
    synced_ = true;
    overflow_ = false;
  }
  if (!synced_ || overflow_) return closed;
  if (building_.size() == max_beams_) {
    overflow_ = true;
    return closed;
  }
  building_.push(bearing_rad_of(n.angle_q6), float(n.distance_m()), n.quality);
  last_angle_q6_ = n.angle_q6;
  return closed;
}

void ScanAssembler::take(io::Scan& out) {
  std::swap(out.bearing_rad, completed_.bearing_rad);
  std::swap(out.range_m, completed_.range_m);
  std::swap(out.quality, completed_.quality);
  completed_.clear();
  completed_.reserve(max_beams_);
}

void ScanAssembler::reset() {
  building_.clear();
  completed_.clear();
  synced_ = false;
  overflow_ = false;
}

}  // namespace floorcast::lidar
