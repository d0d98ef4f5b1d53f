#pragma once
// The robot's last pose on disk (`floorcast run --state FILE`, read back by --resume): written
// atomically every few seconds and on exit, so a run that ends in any way (a signal, a fault,
// a power cut between two writes) resumes from a pose at most that old. Format
// (docs/running.md#state-file): a header line, then key=value lines, SI units:
//
//   floorcast-state 1
//   module=3
//   x=12.5
//   y=4.25
//   theta=1.5707963
//   covariance=vxx,vxy,vxt,vyx,vyy,vyt,vtx,vty,vtt   (m^2, m rad, rad^2; row-major 3x3)
//   t=123.456                                        (robot seconds)
#include <Eigen/Core>
#include <filesystem>

#include "floorcast/core/pose.hpp"

namespace floorcast::robot {

struct RobotState {
  int module = -1;
  core::Pose2 pose;
  Eigen::Matrix3d covariance = Eigen::Matrix3d::Zero();
  double t_s = 0;
};

// Into a caller's buffer without allocating; returns the length (0: the buffer is too small).
std::size_t format_state(const RobotState& s, char* buffer, std::size_t size);
void write_state_file(const std::filesystem::path& path, const RobotState& s);
// Throws floorcast::core::Error naming the file, line and key on anything malformed or missing.
RobotState read_state_file(const std::filesystem::path& path);

}  // namespace floorcast::robot
