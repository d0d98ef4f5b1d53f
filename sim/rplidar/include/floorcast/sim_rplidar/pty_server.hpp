#pragma once
// Serves an RplidarSimulator on a pseudo-terminal from its own thread (as sim_roomba::PtyServer
// serves the Roomba): what the driver under test opens is port(), as it opens /dev/rplidar:
// the pty's slave, or a symbolic link to it that follows the device across close_port() and
// revive(), as a udev rule's /dev/rplidar follows the cable.
#include <atomic>
#include <memory>
#include <string>
#include <thread>

#include "floorcast/core/pose.hpp"
#include "floorcast/core/range_source.hpp"
#include "floorcast/io/clock.hpp"
#include "floorcast/io/serial_port.hpp"
#include "floorcast/sim_rplidar/simulator.hpp"

namespace floorcast::sim_rplidar {

class PtyServer {
 public:
  // `world` and `clock` must outlive the server; `pose` is the LIDAR's pose in the world.
  // link: "" serves the bare slave path; otherwise a symbolic link kept pointing at it.
  PtyServer(const io::Clock& clock, const core::RangeSource& world, const core::Pose2& pose,
            SimOptions options = {}, std::string link = {});
  ~PtyServer();  // stops the thread
  PtyServer(const PtyServer&) = delete;
  PtyServer& operator=(const PtyServer&) = delete;

  // The link, or the slave path of the current pty.
  std::string port() const { return link_.empty() ? pty_->slave_path() : link_; }
  // Thread-safe (the simulator locks its own state): faults, pose, statistics. After
  // revive() this is a new device (a power cycle: not scanning, no faults).
  RplidarSimulator& simulator() { return *simulator_; }
  // The device vanishes (the USB cable pulled): the simulator stops and the pty closes, so its
  // holder sees a hang-up.
  void close_port();
  // The device is plugged in again: a new pty (a new slave path; the link, if any, follows
  // it) served by a freshly booted simulator at the same pose. No-op while it is served.
  void revive();

 private:
  void start();

  const io::Clock& clock_;
  const core::RangeSource& world_;
  core::Pose2 pose_;
  SimOptions options_;
  const std::string link_;
  std::unique_ptr<io::Pty> pty_;
  std::unique_ptr<RplidarSimulator> simulator_;
  std::atomic<bool> stop_{false};
  std::thread thread_;
};

}  // namespace floorcast::sim_rplidar
