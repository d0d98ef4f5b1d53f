#pragma once
// lidar-bridge's loop as a library function: every revolution of `lidar` goes out as the UDP
// scan datagrams of docs/formats.md to `to`. As on the reference robot, where a separate C++
// program read the RPLIDAR and fed MATLAB over UDP, the device can sit on another process (or
// machine) than the robot loop.
#include <atomic>
#include <cstdint>
#include <functional>

#include "floorcast/io/clock.hpp"
#include "floorcast/io/scan.hpp"
#include "floorcast/io/udp_socket.hpp"

namespace floorcast::lidar {

struct BridgeOptions {
  io::UdpEndpoint to = io::UdpEndpoint::loopback(5600);
  std::uint64_t max_scans = 0;  // 0: until stop
  // The bridge run's session number (the receiver restarts its sequence on a new one); 0:
  // drawn from the clock and the process id at start.
  std::uint32_t session = 0;
  core::Duration poll = std::chrono::milliseconds(200);  // how often `stop` is looked at
};

struct BridgeStats {
  std::uint64_t scans = 0, datagrams = 0, unsent = 0;
};

// Runs until `stop` is set, max_scans revolutions were sent, or `lidar` throws (which
// propagates). `on_scan`, when given, sees each revolution after it was sent.
BridgeStats run_bridge(io::ScanSource& lidar, io::UdpSocket& socket, const io::Clock& clock,
                       const BridgeOptions& options, const std::atomic<bool>& stop,
                       const std::function<void(const io::Scan&)>& on_scan = {});

}  // namespace floorcast::lidar
