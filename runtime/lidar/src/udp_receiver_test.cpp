// The receiver on loopback: loss, duplicates, reordering, foreign sender, bad CRC, oversize,
// stale (issue 10, "UDP on loopback").
#include "floorcast/lidar/udp_receiver.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <vector>

#include "floorcast/io_testing/fakes.hpp"
#include "floorcast/lidar/crc32.hpp"

namespace floorcast::lidar {
namespace {

using namespace std::chrono_literals;
using io::UdpEndpoint;
using io::testing::FakeClock;
using Datagrams = std::vector<std::vector<std::uint8_t>>;

io::Scan make_scan(std::size_t n, float range) {
  io::Scan s(n);
  for (std::size_t i = 0; i < n; ++i) s.push(float(i) * 0.017f - 3.1f, range, 40);
  return s;
}

Datagrams datagrams_of(std::size_t beams, std::uint32_t seq, core::Duration device_time,
                       std::uint32_t session = 1) {
  Datagrams out;
  std::array<std::uint8_t, kMaxDatagramSize> buf{};
  encode_scan(make_scan(beams, float(seq)), session, seq, device_time.count(), buf,
              [&](std::span<const std::uint8_t> d) { out.emplace_back(d.begin(), d.end()); });
  return out;
}

struct Loopback {
  FakeClock clock;
  UdpScanReceiver rx;
  io::UdpSocket tx;
  explicit Loopback(ReceiverOptions o = options()) : rx(clock, o) {}
  static ReceiverOptions options() {
    ReceiverOptions o;
    o.bind = UdpEndpoint::loopback(0);
    return o;
  }
  void send(const std::vector<std::uint8_t>& d) { ASSERT_TRUE(tx.send_to(d, rx.local())); }
  void send(const Datagrams& ds) {
    for (const auto& d : ds) send(d);
  }
  bool next(io::Scan& s, core::Duration wait = 50ms) { return rx.next(clock.now() + wait, s); }
};

TEST(UdpScanReceiver, ReassemblesARevolution) {
  Loopback l;
  l.send(datagrams_of(360, 1, 0ms));
  io::Scan s;
  ASSERT_TRUE(l.next(s));
  EXPECT_EQ(s.size(), 360u);
  EXPECT_EQ(s.sequence, 1u);
  EXPECT_FLOAT_EQ(s.range_m[359], 1.0f);
  EXPECT_FLOAT_EQ(s.bearing_rad[200], 200 * 0.017f - 3.1f);
  EXPECT_FALSE(l.next(s, 5ms));  // each revolution once
  EXPECT_EQ(l.rx.stats().delivered, 1u);
}

TEST(UdpScanReceiver, FragmentsInAnyOrderAndDuplicates) {
  Loopback l;
  auto d = datagrams_of(360, 1, 0ms);
  l.send(d[2]);
  l.send(d[0]);
  l.send(d[2]);
  l.send(d[1]);
  l.send(d);  // the whole revolution again, after it completed
  io::Scan s;
  ASSERT_TRUE(l.next(s));
  EXPECT_EQ(s.size(), 360u);
  EXPECT_FALSE(l.next(s, 5ms));
  EXPECT_EQ(l.rx.stats().duplicates, 1u);
  EXPECT_EQ(l.rx.stats().old, 3u);
}

TEST(UdpScanReceiver, LossGivesUpTheRevolutionWhenANewerOneCompletes) {
  Loopback l;
  auto first = datagrams_of(360, 1, 0ms);
  l.send(first[0]);
  l.send(first[2]);  // fragment 1 lost
  l.send(datagrams_of(360, 2, 180ms));
  io::Scan s;
  ASSERT_TRUE(l.next(s));
  EXPECT_EQ(s.sequence, 2u);
  EXPECT_EQ(l.rx.stats().abandoned, 1u);
  l.send(first[1]);  // arrives late: older than what was handed out
  EXPECT_FALSE(l.next(s, 5ms));
  EXPECT_EQ(l.rx.stats().old, 1u);
}

TEST(UdpScanReceiver, ReorderedRevolutionsHandOutTheLatestOnly) {
  Loopback l;
  l.send(datagrams_of(100, 3, 360ms));
  l.send(datagrams_of(100, 2, 180ms));
  io::Scan s;
  ASSERT_TRUE(l.next(s));
  EXPECT_EQ(s.sequence, 3u);
  EXPECT_FALSE(l.next(s, 5ms));
  l.send(datagrams_of(100, 4, 540ms));
  ASSERT_TRUE(l.next(s));
  EXPECT_EQ(s.sequence, 4u);
}

TEST(UdpScanReceiver, RefusesAForeignSender) {
  Loopback l;
  io::UdpSocket stranger(UdpEndpoint{0x7F000002, 0});  // 127.0.0.2: loopback, but not allowed
  for (const auto& d : datagrams_of(100, 1, 0ms)) ASSERT_TRUE(stranger.send_to(d, l.rx.local()));
  io::Scan s;
  EXPECT_FALSE(l.next(s, 20ms));
  EXPECT_EQ(l.rx.stats().foreign, 1u);
}

TEST(UdpScanReceiver, AnAllowedPortRefusesOtherPorts) {
  ReceiverOptions o = Loopback::options();
  io::UdpSocket bridge;
  o.allowed_sender = bridge.local();
  Loopback l(o);
  l.send(datagrams_of(100, 1, 0ms));  // from l.tx: same address, another port
  io::Scan s;
  EXPECT_FALSE(l.next(s, 20ms));
  EXPECT_EQ(l.rx.stats().foreign, 1u);
  for (const auto& d : datagrams_of(100, 1, 0ms)) ASSERT_TRUE(bridge.send_to(d, l.rx.local()));
  EXPECT_TRUE(l.next(s));
}

TEST(UdpScanReceiver, RefusesBadCrcMagicVersionAndOversize) {
  Loopback l;
  auto d = datagrams_of(100, 1, 0ms)[0];
  auto bad = d;
  bad[100] ^= 0x40;
  l.send(bad);
  bad = d;
  bad[1] = 'X';
  l.send(bad);
  bad = d;
  bad[4] = 9;
  l.send(bad);
  l.send(std::vector<std::uint8_t>(2000, 0));  // oversize: larger than any of ours
  auto big = d;
  big.resize(1401);
  l.send(big);
  io::Scan s;
  EXPECT_FALSE(l.next(s, 20ms));
  const auto& st = l.rx.stats();
  EXPECT_EQ(st.bad_crc, 1u);
  EXPECT_EQ(st.bad_magic, 1u);
  EXPECT_EQ(st.bad_version, 1u);
  EXPECT_EQ(st.bad_size, 2u);
  l.send(d);  // the good one still goes through
  EXPECT_TRUE(l.next(s));
}

TEST(UdpScanReceiver, RefusesMoreBeamsThanConfigured) {
  ReceiverOptions o = Loopback::options();
  o.max_beams = 200;
  Loopback l(o);
  l.send(datagrams_of(360, 1, 0ms));
  io::Scan s;
  EXPECT_FALSE(l.next(s, 20ms));
  EXPECT_EQ(l.rx.stats().too_many_beams, 3u);
}

TEST(UdpScanReceiver, DropsARevolutionThatArrivesLate) {
  Loopback l;
  l.send(datagrams_of(100, 1, 0ms));  // arrives at once: fixes the clock offset
  io::Scan s;
  ASSERT_TRUE(l.next(s));
  l.clock.advance(1s);
  l.send(datagrams_of(100, 2, 200ms));  // ended at 0.2 s, seen at 1 s: 0.8 s > max_age 0.4 s
  EXPECT_FALSE(l.next(s, 20ms));
  EXPECT_EQ(l.rx.stats().stale, 1u);
  l.send(datagrams_of(100, 3, 1000ms));
  ASSERT_TRUE(l.next(s));
  EXPECT_EQ(s.sequence, 3u);
  EXPECT_EQ(s.stamp, core::TimePoint(1s));  // device time on the receiver's clock
}

TEST(UdpScanReceiver, DropsAHeldRevolutionNobodyTookInTime) {
  Loopback l;
  for (const auto& d : datagrams_of(100, 1, 0ms)) l.rx.accept_datagram(d, UdpEndpoint::loopback(9));
  l.clock.advance(500ms);  // complete at 0 s, asked for at 0.5 s: older than max_age 0.4 s
  io::Scan s;
  EXPECT_FALSE(l.rx.next(l.clock.now(), s));
  EXPECT_EQ(l.rx.stats().stale, 1u);
}

TEST(UdpScanReceiver, ANewSessionRestartsTheSequence) {
  Loopback l;
  l.send(datagrams_of(100, 50, 0ms, 1));
  io::Scan s;
  ASSERT_TRUE(l.next(s));
  l.send(datagrams_of(100, 1, 0ms, 2));  // the bridge restarted: its clock and count too
  ASSERT_TRUE(l.next(s));
  EXPECT_EQ(s.sequence, 1u);
  EXPECT_EQ(l.rx.stats().sessions, 2u);
}

}  // namespace
}  // namespace floorcast::lidar
