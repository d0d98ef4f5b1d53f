// The driver and the UDP receiver allocate nothing per revolution once warm: every operator new
// in this test binary is counted (as in runtime/mcl/src/allocation_test.cpp), and handing out
// revolutions must not move the counter.
#include <gtest/gtest.h>

#include "floorcast/io_testing/fakes.hpp"
#include "floorcast/lidar/driver.hpp"
#include "floorcast/lidar/udp_receiver.hpp"
#include "floorcast/lidar/udp_scan.hpp"
#include "floorcast/testing/allocations.hpp"

namespace floorcast::lidar {
namespace {

using namespace std::chrono_literals;

TEST(Allocation, DriverHandsOutRevolutionsWithoutAllocating) {
  io::testing::FakeLink link;
  auto put = [&](auto bytes) {
    link.b_to_a->bytes.insert(link.b_to_a->bytes.end(), bytes.begin(), bytes.end());
  };
  put(encode_descriptor(kHealthDescriptor));
  put(encode_health({HealthStatus::Good, 0}));
  put(encode_descriptor(kScanDescriptor));
  for (int r = 0; r < 12; ++r)
    for (int i = 0; i < 360; ++i) put(encode_node({i == 0, 47, std::uint16_t(i * 64), 4000}));
  put(encode_node({true, 47, 0, 4000}));
  io::testing::FakeClock clock;
  RplidarDriver driver(link.a, clock);
  io::Scan scan;
  ASSERT_TRUE(driver.next(clock.now(), scan));  // warm: the buffers exist from here on
  ASSERT_TRUE(driver.next(clock.now(), scan));
  const long before = floorcast::testing::allocation_count();
  for (int i = 0; i < 10; ++i) ASSERT_TRUE(driver.next(clock.now(), scan));
  EXPECT_EQ(floorcast::testing::allocation_count() - before, 0);
  EXPECT_EQ(scan.size(), 360u);
}

TEST(Allocation, UdpReceiverHandsOutRevolutionsWithoutAllocating) {
  io::testing::FakeClock clock;
  ReceiverOptions o;
  o.bind = io::UdpEndpoint::loopback(0);
  UdpScanReceiver rx(clock, o);
  io::UdpSocket tx;
  io::Scan sent(360), got;
  for (int i = 0; i < 360; ++i) sent.push(float(i) * 0.0174f - 3.1f, 2.0f, 47);
  std::array<std::uint8_t, kMaxDatagramSize> buf{};
  const auto send = [&](std::uint32_t seq) {
    encode_scan(sent, 1, seq, 0, buf,
                [&](std::span<const std::uint8_t> d) { tx.send_to(d, rx.local()); });
  };
  for (std::uint32_t seq = 1; seq <= 2; ++seq) {
    send(seq);
    ASSERT_TRUE(rx.next(clock.now() + 1s, got));
  }
  const long before = floorcast::testing::allocation_count();
  for (std::uint32_t seq = 3; seq <= 22; ++seq) {
    send(seq);
    ASSERT_TRUE(rx.next(clock.now() + 1s, got));
  }
  EXPECT_EQ(floorcast::testing::allocation_count() - before, 0);
  EXPECT_EQ(got.sequence, 22u);
}

}  // namespace
}  // namespace floorcast::lidar
