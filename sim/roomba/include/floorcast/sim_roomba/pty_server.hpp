#pragma once
// Serves an OiDevice on a pseudo-terminal from its own thread: what the driver under test (or
// `roomba-sim --pty-link PATH`) opens is the pty's slave, or a symbolic link to it that follows
// the device across a simulated "dead port", as a udev rule's /dev/roomba follows the cable.
#include <atomic>
#include <functional>
#include <memory>
#include <mutex>
#include <string>
#include <thread>

#include "floorcast/io/clock.hpp"
#include "floorcast/io/serial_port.hpp"
#include "floorcast/sim_roomba/oi_device.hpp"

namespace floorcast::sim_roomba {

class PtyServer {
 public:
  // link: "" serves the bare slave path; otherwise a symbolic link kept pointing at it.
  PtyServer(const io::Clock& clock, std::string link = {}, roomba::WheelGeometry wheels = {});
  ~PtyServer();
  PtyServer(const PtyServer&) = delete;
  PtyServer& operator=(const PtyServer&) = delete;

  // What to open: the link, or the slave path of the current pty.
  std::string port() const;
  // Runs f(device) under the server's lock (inject hazards, read what was received).
  template <class F>
  auto with_device(F&& f) {
    std::lock_guard lock(mutex_);
    return f(device_);
  }
  // Dead port: closes the master now (the driver sees EIO / hang-up), and after `down_for`
  // opens a new pty and points the link at it. Without a link the new slave path differs.
  void kill_port(core::Duration down_for);
  const io::Clock& clock() const { return clock_; }

 private:
  void run();

  const io::Clock& clock_;
  const std::string link_;
  mutable std::mutex mutex_;
  OiDevice device_;
  std::unique_ptr<io::Pty> pty_;
  core::TimePoint revive_at_{};
  bool dead_ = false;
  std::atomic<bool> quit_{false};
  std::thread thread_;
};

}  // namespace floorcast::sim_roomba
