#pragma once
// Motion compensation of a LIDAR revolution ("de-skewing"). The RPLIDAR measures its nodes one
// after another over a whole revolution (0.1-0.18 s on an A1), while the robot moves: a Roomba
// turning at 1 rad/s turns 6 degrees between the first node and the last, which shifts a wall
// 5 m away by half a metre across the scan. The filter weighs a scan as if it had been taken at
// one pose (its stamp, the revolution's end), so the skew reads as a poor fit exactly when the
// robot turns: the lost value rose on every turn in place of a relocalization, and after it.
//
// Each reading is moved into the LIDAR frame at the revolution's end: the node at fraction f of
// the revolution (f = i / (n - 1), nodes in measurement order, as the RPLIDAR's stream and
// io::Scan keep them) was taken at the robot pose P_f = (1 - f) * start_in_end, the revolution's
// start pose expressed in its end frame, interpolated linearly (constant velocity over 0.1 s;
// the odometry of the Roomba comes every 15 ms, so the ends are measured, not assumed). Its end
// point, mount^-1 * P_f * mount * (r cos b, r sin b), gives the new bearing and range; a
// no-return keeps range 0 and turns with the robot. The same compensation as the
// "motion-distortion correction" of scanning-laser odometry (e.g. Zhang & Singh 2014, LOAM,
// section IV), with odometry for the motion.
#include "floorcast/core/pose.hpp"
#include "floorcast/io/scan.hpp"

namespace floorcast::robot {

// `start_in_end`: the robot's pose when the revolution began, in the robot frame at its end
// (odometry(end)^-1 * odometry(start)); `mount`: the LIDAR in the robot frame. The scan's
// bearings stop being uniform (scan.uniform is cleared) unless the motion is zero. Allocates
// nothing.
void compensate_motion(io::Scan& scan, const core::Pose2& start_in_end, const core::Pose2& mount);

}  // namespace floorcast::robot
