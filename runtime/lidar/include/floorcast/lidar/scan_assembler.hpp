#pragma once
// Revolutions from the node stream: one revolution is the nodes from one start flag up to the
// next (protocol document, SCAN: "S = 1 indicates a new scan"). The nodes before the first
// start flag belong to a revolution whose beginning was missed, so they are dropped; so is a
// revolution longer than `max_beams` (a stream without start flags is broken, not one long
// scan), and a start flag where the angle does not wrap is not believed. Bearings are converted to
// the counter-clockwise LIDAR frame (docs/frames.md, "the RPLIDAR's angles"), distances to metres,
// 0 staying "no return".
#include <cstddef>
#include <cstdint>

#include "floorcast/io/scan.hpp"
#include "floorcast/lidar/protocol.hpp"

namespace floorcast::lidar {

class ScanAssembler {
 public:
  // The A1 samples 2000 times a second under SCAN and turns at 1..10 Hz (5.5 nominal): 200 to
  // 2000 nodes a revolution; 4096 leaves room.
  explicit ScanAssembler(std::size_t max_beams = 4096);

  // Adds a node; returns true when it closed a revolution, which is then in completed() until
  // the next call that returns true. Allocates nothing after construction.
  bool add(const Node& n);
  const io::Scan& completed() const { return completed_; }
  // Hands the completed revolution over by swapping storage with `out` (no allocation when
  // `out` has reserved max_beams, as a reused Scan has after the first swap).
  void take(io::Scan& out);
  void reset();

  std::uint64_t revolutions() const { return revolutions_; }
  std::uint64_t dropped_revolutions() const { return dropped_; }
  // Start flags ignored because the angle did not wrap (bogus nodes of a misaligned read).
  std::uint64_t spurious_starts() const { return spurious_starts_; }
  // Revolutions closed at a wrap whose start node was lost.
  std::uint64_t implicit_starts() const { return implicit_starts_; }
  std::size_t max_beams() const { return max_beams_; }

 private:
  std::size_t max_beams_;
  io::Scan building_, completed_;
  bool synced_ = false, overflow_ = false;
  std::uint16_t last_angle_q6_ = 0;
  std::uint64_t revolutions_ = 0, dropped_ = 0, spurious_starts_ = 0, implicit_starts_ = 0;
};

}  // namespace floorcast::lidar
