#pragma once
// The runtime's end of lidar-bridge: an io::ScanSource over UDP (docs/formats.md "UDP scan
// packets"). It refuses what is not ours (size, magic, version, CRC, layout) and what does not
// come from the allowed sender; it reassembles revolutions from fragments in any order,
// ignores duplicates and anything not newer than what it already handed out, abandons a
// revolution when a newer one completes first (loss), and drops a revolution older than
// max_age. It hands out the latest complete revolution, each at most once.
//
// Age without a shared clock: the bridge stamps each revolution on its own clock (device time).
// The receiver keeps offset = min(arrival - device time) over a sliding window of revolutions
// (the one-way delay of the fastest datagram, plus the clock difference), so device time +
// offset is when the revolution would have arrived with no queueing; a revolution that sat in
// a socket buffer is older by what it waited, and that is what max_age bounds. The window lets
// the estimate follow the two clocks' drift. A new session number (the bridge restarted)
// starts the sequence and the offset afresh.
#include <bitset>
#include <cstdint>
#include <optional>
#include <vector>

#include "floorcast/io/clock.hpp"
#include "floorcast/io/scan.hpp"
#include "floorcast/io/udp_socket.hpp"
#include "floorcast/lidar/udp_scan.hpp"

namespace floorcast::lidar {

struct ReceiverOptions {
  io::UdpEndpoint bind = io::UdpEndpoint::loopback(5600);
  // Only datagrams from this address are taken; port 0: any port of it; address 0 (0.0.0.0):
  // any sender at all.
  io::UdpEndpoint allowed_sender = io::UdpEndpoint::loopback(0);
  // The A1 turns at ~5.5 Hz: a revolution older than about two periods is no longer "now".
  core::Duration max_age = std::chrono::milliseconds(400);
  std::size_t max_beams = 4096;
};

struct ReceiverStats {
  std::uint64_t datagrams = 0, accepted = 0;
  std::uint64_t bad_size = 0, bad_magic = 0, bad_version = 0, bad_crc = 0, bad_layout = 0;
  std::uint64_t foreign = 0, too_many_beams = 0;
  std::uint64_t duplicates = 0, old = 0;  // fragments already held / of revolutions not newer
  std::uint64_t abandoned = 0;            // incomplete revolutions given up (a fragment lost)
  std::uint64_t stale = 0, delivered = 0, sessions = 0;
};

class UdpScanReceiver final : public io::ScanSource {
 public:
  UdpScanReceiver(const io::Clock& clock, ReceiverOptions options = {});
  // The latest complete revolution not yet handed out and not older than max_age; waits for
  // one until `deadline`. out.stamp: the revolution's time on this receiver's clock (device
  // time + offset); out.sequence: the bridge's sequence number.
  bool next(core::TimePoint deadline, io::Scan& out) override;

  io::UdpEndpoint local() const { return socket_.local(); }
  const ReceiverStats& stats() const { return stats_; }
  const ReceiverOptions& options() const { return options_; }

  // One datagram as if it had arrived from `from` now (the socket path calls this; tests and
  // the fuzzer may too).
  void accept_datagram(std::span<const std::uint8_t> bytes, io::UdpEndpoint from);

 private:
  struct Slot {
    bool used = false;
    std::uint32_t sequence = 0;
    std::int64_t device_time_ns = 0;
    std::uint16_t beam_count = 0;
    std::uint8_t fragment_count = 0;
    std::size_t received = 0;
    std::bitset<kMaxFragments> have;
    io::Scan scan;
  };
  void drain();
  void complete(Slot& slot);
  void new_session(std::uint32_t session);
  bool newer_than_delivered(std::uint32_t sequence) const;
  core::Duration offset() const;

  const io::Clock& clock_;
  ReceiverOptions options_;
  io::UdpSocket socket_;
  std::vector<std::uint8_t> datagram_;  // one more than kMaxDatagramSize: oversize shows
  std::array<Slot, 4> slots_;
  io::Scan ready_;
  bool have_ready_ = false;
  std::optional<std::uint32_t> session_, delivered_, ready_sequence_;
  // Sliding minimum of arrival - device time: two half-windows of kOffsetWindow revolutions.
  static constexpr int kOffsetWindow = 32;
  std::optional<core::Duration> offset_now_, offset_prev_;
  int offset_count_ = 0;
  ReceiverStats stats_;
};

}  // namespace floorcast::lidar
