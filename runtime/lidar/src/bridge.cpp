#include "floorcast/lidar/bridge.hpp"

#include <unistd.h>

#include <array>
#include <chrono>

#include "floorcast/lidar/udp_scan.hpp"

namespace floorcast::lidar {

BridgeStats run_bridge(io::ScanSource& lidar, io::UdpSocket& socket, const io::Clock& clock,
                       const BridgeOptions& options, const std::atomic<bool>& stop,
                       const std::function<void(const io::Scan&)>& on_scan) {
  std::uint32_t session = options.session;
  if (session == 0) {
    const auto t = std::chrono::steady_clock::now().time_since_epoch().count();
    session = std::uint32_t(t) ^ std::uint32_t(t >> 32) ^ (std::uint32_t(::getpid()) << 16);
    if (session == 0) session = 1;
  }
  BridgeStats stats;
  io::Scan scan(4096);
  std::array<std::uint8_t, kMaxDatagramSize> buffer{};
  std::uint32_t sequence = 0;
  while (!stop.load() && (options.max_scans == 0 || stats.scans < options.max_scans)) {
    if (!lidar.next(clock.now() + options.poll, scan)) continue;
    if (scan.size() == 0) continue;
    ++sequence;
    encode_scan(scan, session, sequence, scan.stamp.time_since_epoch().count(), buffer,
                [&](std::span<const std::uint8_t> d) {
                  ++stats.datagrams;
                  if (!socket.send_to(d, options.to)) ++stats.unsent;
                });
    ++stats.scans;
    if (on_scan) on_scan(scan);
  }
  return stats;
}

}  // namespace floorcast::lidar
