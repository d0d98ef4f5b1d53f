#pragma once
// Serves an RplidarSimulator on a pseudo-terminal from its own thread (as sim_roomba::PtyServer
// serves the Roomba): what the driver under test opens is port(), as it opens /dev/rplidar.
#include <atomic>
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
  PtyServer(const io::Clock& clock, const core::RangeSource& world, const core::Pose2& pose,
            SimOptions options = {});
  ~PtyServer();  // stops the thread
  PtyServer(const PtyServer&) = delete;
  PtyServer& operator=(const PtyServer&) = delete;

  std::string port() const { return pty_.slave_path(); }
  // Thread-safe (the simulator locks its own state): faults, pose, statistics.
  RplidarSimulator& simulator() { return simulator_; }
  // The device vanishes (the USB cable pulled): the simulator stops and the pty closes, so its
  // holder sees a hang-up.
  void close_port();

 private:
  io::Pty pty_;
  RplidarSimulator simulator_;
  std::atomic<bool> stop_{false};
  std::thread thread_;
};

}  // namespace floorcast::sim_rplidar
