#include "floorcast/io/udp_socket.hpp"

#include <arpa/inet.h>
#include <netinet/in.h>
#include <poll.h>
#include <sys/socket.h>
#include <unistd.h>

#include <cerrno>
#include <charconv>
#include <cstring>
#include <utility>

#include "floorcast/core/error.hpp"

namespace floorcast::io {
namespace {

sockaddr_in to_sockaddr(UdpEndpoint e) {
  sockaddr_in a{};
  a.sin_family = AF_INET;
  a.sin_addr.s_addr = htonl(e.address);
  a.sin_port = htons(e.port);
  return a;
}

UdpEndpoint from_sockaddr(const sockaddr_in& a) {
  return {ntohl(a.sin_addr.s_addr), ntohs(a.sin_port)};
}

}  // namespace

UdpEndpoint UdpEndpoint::parse(std::string_view text) {
  const auto colon = text.rfind(':');
  const std::string host(text.substr(0, colon));
  UdpEndpoint e{0, 0};
  in_addr addr{};
  if (host.empty() || inet_pton(AF_INET, host.c_str(), &addr) != 1)
    core::fail("UDP address '", text, "': expected an IPv4 address a.b.c.d[:port]");
  e.address = ntohl(addr.s_addr);
  if (colon != std::string_view::npos) {
    const auto p = text.substr(colon + 1);
    unsigned port = 0;
    const auto [end, ec] = std::from_chars(p.data(), p.data() + p.size(), port);
    if (p.empty() || ec != std::errc{} || end != p.data() + p.size() || port > 65535)
      core::fail("UDP address '", text, "': port '", p, "' is not a number in 0..65535");
    e.port = std::uint16_t(port);
  }
  return e;
}

std::string UdpEndpoint::to_string() const {
  return core::str_cat((address >> 24) & 0xFF, '.', (address >> 16) & 0xFF, '.',
                       (address >> 8) & 0xFF, '.', address & 0xFF, ':', port);
}

UdpSocket::UdpSocket(UdpEndpoint local) {
  fd_ = ::socket(AF_INET, SOCK_DGRAM | SOCK_CLOEXEC | SOCK_NONBLOCK, 0);
  if (fd_ < 0) core::fail("UDP socket: ", std::strerror(errno));
  const sockaddr_in a = to_sockaddr(local);
  if (::bind(fd_, reinterpret_cast<const sockaddr*>(&a), sizeof a) != 0) {
    const int err = errno;
    ::close(fd_);
    fd_ = -1;
    core::fail("UDP socket: cannot bind ", local.to_string(), ": ", std::strerror(err));
  }
}

UdpSocket::~UdpSocket() {
  if (fd_ >= 0) ::close(fd_);
}

UdpSocket::UdpSocket(UdpSocket&& other) noexcept : fd_(std::exchange(other.fd_, -1)) {}

UdpSocket& UdpSocket::operator=(UdpSocket&& other) noexcept {
  if (this != &other) {
    if (fd_ >= 0) ::close(fd_);
    fd_ = std::exchange(other.fd_, -1);
  }
  return *this;
}

UdpEndpoint UdpSocket::local() const {
  sockaddr_in a{};
  socklen_t len = sizeof a;
  if (::getsockname(fd_, reinterpret_cast<sockaddr*>(&a), &len) != 0)
    core::fail("UDP socket: getsockname: ", std::strerror(errno));
  return from_sockaddr(a);
}

bool UdpSocket::send_to(std::span<const std::uint8_t> bytes, UdpEndpoint to) {
  const sockaddr_in a = to_sockaddr(to);
  for (;;) {
    const auto n = ::sendto(fd_, bytes.data(), bytes.size(), 0,
                            reinterpret_cast<const sockaddr*>(&a), sizeof a);
    if (n >= 0) return true;
    if (errno == EINTR) continue;
    // (EWOULDBLOCK == EAGAIN on Linux.) A full send buffer or an ICMP "port unreachable" from an
    // earlier datagram: the datagram is lost, which UDP allows and the receiver's sequence numbers
    // account for.
    if (errno == EAGAIN || errno == ECONNREFUSED || errno == ENOBUFS) return false;
    core::fail("UDP socket: send to ", to.to_string(), " (", bytes.size(),
               " bytes): ", std::strerror(errno));
  }
}

std::optional<Datagram> UdpSocket::receive(std::span<std::uint8_t> into, core::Duration timeout) {
  for (;;) {
    sockaddr_in a{};
    socklen_t len = sizeof a;
    const auto n =
        ::recvfrom(fd_, into.data(), into.size(), MSG_TRUNC, reinterpret_cast<sockaddr*>(&a), &len);
    if (n >= 0) {
      Datagram d;
      d.size = std::size_t(n);
      d.truncated = d.size > into.size();
      d.from = from_sockaddr(a);
      return d;
    }
    if (errno == EINTR || errno == ECONNREFUSED) continue;
    if (errno != EAGAIN) core::fail("UDP socket: receive: ", std::strerror(errno));
    if (timeout <= core::Duration::zero()) return std::nullopt;
    pollfd p{fd_, POLLIN, 0};
    const auto ns = timeout.count();
    timespec ts{time_t(ns / 1'000'000'000), long(ns % 1'000'000'000)};
    const int r = ::ppoll(&p, 1, &ts, nullptr);
    if (r < 0 && errno != EINTR) core::fail("UDP socket: poll: ", std::strerror(errno));
    if (r == 0) return std::nullopt;
    timeout = core::Duration::zero();  // readable now (or interrupted): one more non-blocking try
  }
}

}  // namespace floorcast::io
