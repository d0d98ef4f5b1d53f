#pragma once
// Test helper: a small room and a drive through it as a floorcast log (odometry in an offset
// frame, 360-reading scans at 2 cm noise with reference poses).
#include <cmath>
#include <numbers>
#include <ostream>
#include <sstream>
#include <string>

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

// One of drive_log's scans as a CARMEN FLASER line up to its stamps: its 180 readings from -90
// degrees (every reading 90 .. 269 of the 360 from -180; a no-return as CARMEN's 81.83 m), then
// the laser pose and the odometry fields, both the reference pose. The caller writes the stamps.
inline void write_flaser_fields(std::ostream& f, const logs::ScanRecord& s) {
  f << "FLASER 180";
  for (std::size_t i = 90; i < 270; ++i) {
    const double r = double(s.ranges[i]);
    f << " " << (r > 0 ? r : 81.83);
  }
  const core::Pose2 p = *s.reference;
  f << " " << p.x << " " << p.y << " " << p.theta << " " << p.x << " " << p.y << " " << p.theta;
}

// drive_log as a CARMEN log, as the corrected Intel log is written: one FLASER line per scan
// (its 180 readings from -90 degrees: every reading 90 .. 269 of the 360 from -180; a no-return
// as CARMEN's 81.83 m), the laser pose and the odometry fields both the reference pose, and
// between the scans the ODOM lines of drive_log's odometry, a PARAM line and a comment.
inline std::string drive_carmen_text(const logs::Log& drive) {
  std::ostringstream f;
  f.precision(9);
  f << "# a CARMEN log from drive_log\nPARAM robot_front_laser_max 81.83\n";
  std::size_t o = 0;
  for (const auto& s : drive.scans) {
    for (; o < drive.odometry.size() && drive.odometry[o].stamp <= s.stamp; ++o) {
      const logs::OdometryRecord& r = drive.odometry[o];
      f << "ODOM " << r.pose.x << " " << r.pose.y << " " << r.pose.theta << " " << r.v_mps << " "
        << r.w_radps << " 0 " << core::to_seconds(r.stamp) << " host " << core::to_seconds(r.stamp)
        << "\n";
    }
    write_flaser_fields(f, s);
    f << " " << core::to_seconds(s.stamp) << " host " << core::to_seconds(s.stamp) << "\n";
  }
  return f.str();
}

}  // namespace floorcast::replay::testing
