#pragma once
// Test helper: a small room and a drive through it as a floorcast log (odometry in an offset
// frame, 360-reading scans at 2 cm noise with reference poses).
#include <cmath>
#include <numbers>

#include "floorcast/logs/log.hpp"
#include "floorcast/mcl/rng.hpp"
#include "floorcast/mcl_testing/test_table.hpp"

namespace floorcast::replay::testing {

using mcl::testing::SyntheticGrid;

inline SyntheticGrid small_room() {
  SyntheticGrid g(50, 70, 0.1, {2.0, -1.0});
  g.border();
  g.box(10, 20, 20, 28);
  g.box(35, 50, 44, 55);
  return g;
}

// A drive around the room as a floorcast log: odometry = truth with a constant offset frame,
// scans with reference poses.
inline logs::Log drive_log(const SyntheticGrid& g) {
  logs::Log log;
  log.format = "floorcast";
  mcl::Rng rng(3);
  const core::Pose2 odom_frame{10, -4, 1.0};
  core::Pose2 p{2.0 + 1.0, -1.0 + 1.0, 0.0};
  core::TimePoint t{};
  for (int i = 0; i < 60; ++i) {
    if (i % 15 == 0 && i > 0) {
      for (int k = 0; k < 5; ++k) {  // turn left 90 degrees in place
        p.theta = core::wrap_angle(p.theta + std::numbers::pi / 10);
        t += std::chrono::milliseconds(200);
        log.odometry.push_back({t, odom_frame.compose(p), 0, 0});
      }
    }
    p.x += 0.2 * std::cos(p.theta);
    p.y += 0.2 * std::sin(p.theta);
    t += std::chrono::milliseconds(200);
    log.odometry.push_back({t, odom_frame.compose(p), 0.2, 0});
    logs::ScanRecord s;
    s.stamp = t;
    s.angle_min_rad = -std::numbers::pi;
    s.angle_increment_rad = std::numbers::pi / 180;
    s.ranges = mcl::testing::simulate_scan(g, p, {}, 360, s.angle_min_rad, s.angle_increment_rad,
                                           12.0, 0.02, rng);
    s.reference = p;
    log.scans.push_back(s);
  }
  return log;
}

}  // namespace floorcast::replay::testing
