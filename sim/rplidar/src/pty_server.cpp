#include "floorcast/sim_rplidar/pty_server.hpp"

namespace floorcast::sim_rplidar {

PtyServer::PtyServer(const io::Clock& clock, const core::RangeSource& world,
                     const core::Pose2& pose, SimOptions options, std::string link)
    : clock_(clock), world_(world), pose_(pose), options_(options), link_(std::move(link)) {
  start();
}

PtyServer::~PtyServer() { close_port(); }

void PtyServer::start() {
  simulator_.reset();  // it holds the old pty
  pty_ = std::make_unique<io::Pty>(clock_);
  if (!link_.empty()) pty_->link(link_);
  simulator_ = std::make_unique<RplidarSimulator>(*pty_, clock_, world_, options_);
  simulator_->set_pose(pose_);
  stop_ = false;
  thread_ = std::thread([this] { simulator_->run(stop_); });
}

void PtyServer::close_port() {
  stop_ = true;
  if (thread_.joinable()) thread_.join();
  pty_->close();
}

void PtyServer::revive() {
  if (thread_.joinable()) return;
  start();
}

}  // namespace floorcast::sim_rplidar
