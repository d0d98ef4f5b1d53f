#pragma once
// A UDP/IPv4 socket for the LIDAR bridge and the runtime's scan receiver (DESIGN.md: the bridge
// forwards scans over UDP, as on the reference robot). Loopback by default: a socket bound to
// 127.0.0.1 is unreachable from the network, so a robot that needs no remote bridge exposes
// nothing. receive() waits with ppoll() and reports the sender, so the receiver can refuse
// foreign ones, and the datagram's true size (MSG_TRUNC), so an oversize one is refused rather
// than silently cut.
#include <cstddef>
#include <cstdint>
#include <optional>
#include <span>
#include <string>
#include <string_view>

#include "floorcast/core/time.hpp"

namespace floorcast::io {

// An IPv4 address and port, host byte order. port 0: any port (a sender filter) or an
// ephemeral one (a bind address).
struct UdpEndpoint {
  std::uint32_t address = 0x7F000001;  // 127.0.0.1
  std::uint16_t port = 0;

  static UdpEndpoint loopback(std::uint16_t port = 0) { return {0x7F000001, port}; }
  // "a.b.c.d:port" or "a.b.c.d" (port 0); throws floorcast::core::Error naming the text.
  static UdpEndpoint parse(std::string_view text);
  std::string to_string() const;
  friend bool operator==(const UdpEndpoint&, const UdpEndpoint&) = default;
};

struct Datagram {
  std::size_t size = 0;    // the datagram's full size, even when larger than the buffer
  bool truncated = false;  // size > the buffer: only the buffer's bytes were kept
  UdpEndpoint from;
};

class UdpSocket {
 public:
  // Binds `local` (an ephemeral port when local.port == 0). Throws floorcast::core::Error with the
  // address and errno text.
  explicit UdpSocket(UdpEndpoint local = UdpEndpoint::loopback());
  ~UdpSocket();
  UdpSocket(UdpSocket&& other) noexcept;
  UdpSocket& operator=(UdpSocket&& other) noexcept;
  UdpSocket(const UdpSocket&) = delete;
  UdpSocket& operator=(const UdpSocket&) = delete;

  // The bound address (with the port the kernel chose).
  UdpEndpoint local() const;
  // Sends one datagram; throws on an error other than a full buffer or a refused port (UDP
  // gives no delivery guarantee, so those are the receiver's loss, counted by it).
  // Returns false when the datagram was not sent for one of those reasons.
  bool send_to(std::span<const std::uint8_t> bytes, UdpEndpoint to);
  // Waits up to `timeout` (real time) for a datagram; nullopt when none came. Timeout 0 polls.
  std::optional<Datagram> receive(std::span<std::uint8_t> into, core::Duration timeout);
  int fd() const { return fd_; }

 private:
  int fd_ = -1;
};

}  // namespace floorcast::io
