// libFuzzer target: UDP scan datagrams. The parser must never read outside the datagram, and
// whatever it accepts the receiver must take without error; the input is also split into
// several datagrams (at 0xFF bytes) so reassembly sees duplicates and reordering.
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <span>

#include "floorcast/io_testing/fakes.hpp"
#include "floorcast/lidar/udp_receiver.hpp"
#include "floorcast/lidar/udp_scan.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace floorcast::lidar;
  const std::span<const std::uint8_t> bytes(data, size);
  const ParsedPacket p = parse_scan_datagram(bytes);
  if (p.status == PacketStatus::Ok) {
    const std::size_t k = p.header.fragment_beams;
    if (p.ranges.size() != 4 * k || p.qualities.size() != k) std::abort();
    for (std::size_t i = 0; i < k; ++i)
      if (!(load_f32(p.ranges.data() + 4 * i) >= 0.0f)) std::abort();
  }
  static floorcast::io::testing::FakeClock clock;
  static UdpScanReceiver receiver = [] {
    ReceiverOptions o;
    o.bind = floorcast::io::UdpEndpoint::loopback(0);
    return UdpScanReceiver(clock, o);
  }();
  receiver.accept_datagram(bytes, floorcast::io::UdpEndpoint::loopback(1));
  std::size_t start = 0;
  for (std::size_t i = 0; i <= size; ++i)
    if (i == size || data[i] == 0xFF) {
      receiver.accept_datagram(bytes.subspan(start, i - start),
                               floorcast::io::UdpEndpoint::loopback(1));
      start = i + 1;
    }
  floorcast::io::Scan scan;
  if (receiver.next(clock.now(), scan) && scan.size() != scan.bearing_rad.size()) std::abort();
  return 0;
}
