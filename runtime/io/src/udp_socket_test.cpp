#include "floorcast/io/udp_socket.hpp"

#include <gtest/gtest.h>

#include <array>
#include <chrono>

#include "floorcast/core/error.hpp"

namespace floorcast::io {
namespace {

using namespace std::chrono_literals;

TEST(UdpEndpoint, ParsesAndPrints) {
  const auto e = UdpEndpoint::parse("127.0.0.1:5600");
  EXPECT_EQ(e.address, 0x7F000001u);
  EXPECT_EQ(e.port, 5600);
  EXPECT_EQ(e.to_string(), "127.0.0.1:5600");
  EXPECT_EQ(UdpEndpoint::parse("10.1.2.3").port, 0);
  EXPECT_THROW(UdpEndpoint::parse("localhost:5600"), core::Error);
  EXPECT_THROW(UdpEndpoint::parse("127.0.0.1:70000"), core::Error);
  EXPECT_THROW(UdpEndpoint::parse("127.0.0.1:"), core::Error);
  EXPECT_THROW(UdpEndpoint::parse("127.0.0.1:56x"), core::Error);
}

TEST(UdpSocket, SendsAndReceivesOnLoopbackWithTheSender) {
  UdpSocket rx, tx;
  const std::array<std::uint8_t, 3> msg{1, 2, 3};
  ASSERT_TRUE(tx.send_to(msg, rx.local()));
  std::array<std::uint8_t, 16> buf{};
  const auto d = rx.receive(buf, 1s);
  ASSERT_TRUE(d);
  EXPECT_EQ(d->size, 3u);
  EXPECT_FALSE(d->truncated);
  EXPECT_EQ(d->from, tx.local());
  EXPECT_EQ(buf[2], 3);
}

TEST(UdpSocket, ReportsTheTrueSizeOfAnOversizeDatagram) {
  UdpSocket rx, tx;
  std::array<std::uint8_t, 100> msg{};
  ASSERT_TRUE(tx.send_to(msg, rx.local()));
  std::array<std::uint8_t, 10> buf{};
  const auto d = rx.receive(buf, 1s);
  ASSERT_TRUE(d);
  EXPECT_EQ(d->size, 100u);
  EXPECT_TRUE(d->truncated);
}

TEST(UdpSocket, TimesOutWhenNothingCame) {
  UdpSocket rx;
  std::array<std::uint8_t, 16> buf{};
  const auto t0 = std::chrono::steady_clock::now();
  EXPECT_FALSE(rx.receive(buf, 20ms));
  EXPECT_GE(std::chrono::steady_clock::now() - t0, 19ms);
  EXPECT_FALSE(rx.receive(buf, 0ms));
}

TEST(UdpSocket, RefusesAnAddressInUse) {
  UdpSocket a;
  EXPECT_THROW(UdpSocket{a.local()}, core::Error);
}

}  // namespace
}  // namespace floorcast::io
