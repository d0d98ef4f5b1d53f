#include "floorcast/lidar/driver.hpp"

#include <gtest/gtest.h>

#include <deque>
#include <vector>

#include "floorcast/core/error.hpp"
#include "floorcast/io_testing/fakes.hpp"

namespace floorcast::lidar {
namespace {

using io::testing::FakeClock;

// A scripted A1 behind io::ByteStream: it answers each request the moment it is written (the
// pty tests against the simulator cover real timing).
class ScriptedLidar final : public io::ByteStream {
 public:
  std::vector<std::uint8_t> written;
  std::deque<std::uint8_t> out;
  std::deque<Health> health{{HealthStatus::Good, 0}};
  std::vector<std::uint8_t> scan_bytes;  // sent after the SCAN descriptor
  int resets = 0;

  std::size_t read(std::span<std::uint8_t> into, core::TimePoint) override {
    std::size_t n = 0;
    while (n < into.size() && !out.empty()) {
      into[n++] = out.front();
      out.pop_front();
    }
    return n;
  }
  void write(std::span<const std::uint8_t> b) override {
    written.insert(written.end(), b.begin(), b.end());
    if (b.size() != 2 || b[0] != 0xA5) return;
    const auto put = [&](auto a) { out.insert(out.end(), a.begin(), a.end()); };
    switch (Command(b[1])) {
      case Command::GetInfo: {
        put(encode_descriptor(kInfoDescriptor));
        DeviceInfo info;
        info.model = 0x18;
        info.firmware_major = 1;
        info.firmware_minor = 29;
        put(encode_info(info));
        break;
      }
      case Command::GetHealth:
        put(encode_descriptor(kHealthDescriptor));
        put(encode_health(health.front()));
        if (health.size() > 1) health.pop_front();
        break;
      case Command::Scan:
        put(std::array<std::uint8_t, 3>{0x12, 0x34, 0xA5});  // junk before the descriptor
        put(encode_descriptor(kScanDescriptor));
        put(scan_bytes);
        break;
      case Command::Reset:
        ++resets;
        out.clear();
        break;
      case Command::Stop:
        out.clear();
        break;
    }
  }
};

std::vector<std::uint8_t> revolutions(int count, int nodes) {
  std::vector<std::uint8_t> v;
  for (int r = 0; r < count; ++r)
    for (int i = 0; i < nodes; ++i) {
      const auto b = encode_node(
          {i == 0, 40, std::uint16_t(i * kFullTurnQ6 / nodes), std::uint16_t(4000 + r)});
      v.insert(v.end(), b.begin(), b.end());
    }
  return v;
}

TEST(RplidarDriver, InfoAndHealth) {
  ScriptedLidar dev;
  FakeClock clock;
  RplidarDriver d(dev, clock);
  const DeviceInfo info = d.get_info();
  EXPECT_EQ(info.model, 0x18);
  EXPECT_EQ(info.firmware_minor, 29);
  EXPECT_EQ(d.get_health().status, HealthStatus::Good);
  EXPECT_EQ(dev.written, (std::vector<std::uint8_t>{0xA5, 0x50, 0xA5, 0x52}));
}

TEST(RplidarDriver, NoAnswerIsAnErrorThatSaysSo) {
  io::testing::FakeLink link;  // nobody on the other end
  FakeClock clock;
  RplidarDriver d(link.a, clock);
  try {
    d.get_info();
    FAIL();
  } catch (const core::Error& e) {
    EXPECT_NE(std::string(e.what()).find("no answer to GET_INFO"), std::string::npos) << e.what();
  }
}

TEST(RplidarDriver, HandsOutWholeRevolutionsAndRunsTheMotorByDtr) {
  ScriptedLidar dev;
  dev.scan_bytes = revolutions(3, 360);
  FakeClock clock;
  std::vector<bool> dtr;
  DriverOptions o;
  o.set_dtr = [&](bool v) { dtr.push_back(v); };
  {
    RplidarDriver d(dev, clock, o);
    io::Scan scan;
    ASSERT_TRUE(d.next(clock.now(), scan));
    EXPECT_EQ(scan.size(), 360u);
    EXPECT_EQ(scan.sequence, 1u);
    EXPECT_FLOAT_EQ(scan.range_m[0], 1.0f);
    ASSERT_TRUE(d.next(clock.now(), scan));
    EXPECT_FLOAT_EQ(scan.range_m[10], 4001 / 4000.0f);
    // The third revolution has no closing start flag yet.
    EXPECT_FALSE(d.next(clock.now(), scan));
    ASSERT_EQ(dtr, std::vector<bool>{false});  // motor on: DTR cleared
  }
  EXPECT_EQ(dtr, (std::vector<bool>{false, true}));  // the destructor stopped the motor
  const std::vector<std::uint8_t> tail(dev.written.end() - 2, dev.written.end());
  EXPECT_EQ(tail, (std::vector<std::uint8_t>{0xA5, 0x25}));  // STOP
}

TEST(RplidarDriver, HealthErrorIsResetAndReported) {
  ScriptedLidar dev;
  dev.health = {{HealthStatus::Error, 0x8005}, {HealthStatus::Good, 0}};
  dev.scan_bytes = revolutions(2, 10);
  FakeClock clock;
  std::vector<std::string> said;
  DriverOptions o;
  o.report = [&](const std::string& s) { said.push_back(s); };
  RplidarDriver d(dev, clock, o);
  io::Scan scan;
  ASSERT_TRUE(d.next(clock.now(), scan));
  EXPECT_EQ(dev.resets, 1);
  ASSERT_EQ(said.size(), 2u);
  EXPECT_NE(said[0].find("error, code 0x8005; resetting"), std::string::npos) << said[0];
}

TEST(RplidarDriver, ASilentScanIsRestartedThroughTheHealthCheck) {
  ScriptedLidar dev;
  dev.scan_bytes = revolutions(2, 10);
  FakeClock clock;
  std::vector<std::string> said;
  DriverOptions o;
  o.report = [&](const std::string& s) { said.push_back(s); };
  RplidarDriver d(dev, clock, o);
  io::Scan scan;
  ASSERT_TRUE(d.next(clock.now(), scan));
  clock.advance(std::chrono::milliseconds(500));
  EXPECT_FALSE(d.next(clock.now(), scan));  // silent, but not for long
  EXPECT_TRUE(d.scanning());
  clock.advance(std::chrono::milliseconds(600));
  dev.health = {{HealthStatus::Error, 0x8005}, {HealthStatus::Good, 0}};  // it tripped meanwhile
  EXPECT_FALSE(d.next(clock.now(), scan));
  EXPECT_FALSE(d.scanning());
  ASSERT_EQ(said.size(), 1u);
  EXPECT_NE(said[0].find("no revolution for 1.1 s; restarting the scan"), std::string::npos)
      << said[0];
  ASSERT_TRUE(d.next(clock.now(), scan));  // GET_HEALTH (error) -> RESET -> GET_HEALTH -> SCAN
  EXPECT_EQ(dev.resets, 1);
  EXPECT_EQ(scan.size(), 10u);
}

TEST(RplidarDriver, PersistentHealthErrorIsThrown) {
  ScriptedLidar dev;
  dev.health = {{HealthStatus::Error, 0x8005}};
  FakeClock clock;
  RplidarDriver d(dev, clock);
  io::Scan scan;
  EXPECT_THROW(d.next(clock.now(), scan), core::Error);
  EXPECT_EQ(dev.resets, 1);
}

}  // namespace
}  // namespace floorcast::lidar
