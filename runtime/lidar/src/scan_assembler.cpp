#include "floorcast/lidar/scan_assembler.hpp"

#include <utility>

#include "floorcast/core/error.hpp"

namespace floorcast::lidar {

ScanAssembler::ScanAssembler(std::size_t max_beams)
    : max_beams_(max_beams), building_(max_beams), completed_(max_beams) {
  if (max_beams == 0 || max_beams > 65535)
    fail("RPLIDAR scan assembler: max_beams ", max_beams, " (expected 1..65535)");
}

bool ScanAssembler::add(const Node& n) {
  bool closed = false;
  if (n.start) {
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
