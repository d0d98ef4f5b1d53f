#pragma once
// A LIDAR revolution as the runtime sees it, and ScanSource, the seam it comes through: the
// RPLIDAR on a serial port, the UDP receiver of lidar-bridge's datagrams, a log, or the
// simulator all hand out the same Scan.
#include <cstddef>
#include <cstdint>
#include <optional>
#include <vector>

#include "floorcast/core/time.hpp"

namespace floorcast::io {

// One revolution in the LIDAR frame (docs/frames.md): beam i has bearing bearing_rad[i]
// (counter-clockwise from the LIDAR's +x, in [-pi, pi) or [0, 2 pi)), range range_m[i] (metres;
// 0 = no return) and the device's quality (0..255; 0 where the device gives none). The RPLIDAR
// measures at irregular bearings, so they are explicit rather than angle_min + i * increment.
//
// A source whose beams are uniformly spaced by construction (a scanning laser in a log, a
// simulator) also states the exact spacing in `uniform`: bearing_rad[i] is then
// float(angle_min_rad + i * angle_increment_rad), and a consumer that works on uniform angles
// (mcl::ScanView) takes these doubles instead of re-deriving them from rounded floats.
struct UniformBearings {
  double angle_min_rad = 0.0;
  double angle_increment_rad = 0.0;
};

struct Scan {
  core::TimePoint stamp;       // when the revolution ended, on the robot's clock
  std::uint32_t sequence = 0;  // the source's revolution counter
  std::vector<float> bearing_rad;
  std::vector<float> range_m;
  std::vector<std::uint8_t> quality;
  std::optional<UniformBearings> uniform;  // unset: the bearings are all there is

  // Room for `beams` without allocating again (the loop reuses one Scan).
  explicit Scan(std::size_t beams = 0) { reserve(beams); }
  void reserve(std::size_t beams) {
    bearing_rad.reserve(beams);
    range_m.reserve(beams);
    quality.reserve(beams);
  }
  std::size_t size() const { return range_m.size(); }
  void clear() {
    uniform.reset();
    bearing_rad.clear();
    range_m.clear();
    quality.clear();
  }
  void push(float bearing, float range, std::uint8_t q = 0) {
    bearing_rad.push_back(bearing);
    range_m.push_back(range);
    quality.push_back(q);
  }
};

class ScanSource {
 public:
  virtual ~ScanSource() = default;
  // The next complete revolution, waiting until `deadline` at most. Fills `out` (reusing its
  // storage) and returns true, or returns false when none came in time. Throws on a fault
  // that needs the caller (a device gone for good).
  virtual bool next(core::TimePoint deadline, Scan& out) = 0;
};

}  // namespace floorcast::io
