#include "floorcast/sim_rplidar/pty_server.hpp"

namespace floorcast::sim_rplidar {

PtyServer::PtyServer(const io::Clock& clock, const core::RangeSource& world,
                     const core::Pose2& pose, SimOptions options)
    : pty_(clock), simulator_(pty_, clock, world, options) {
  simulator_.set_pose(pose);
  thread_ = std::thread([this] { simulator_.run(stop_); });
}

PtyServer::~PtyServer() { close_port(); }

void PtyServer::close_port() {
  stop_ = true;
  if (thread_.joinable()) thread_.join();
  pty_.close();
}

}  // namespace floorcast::sim_rplidar
