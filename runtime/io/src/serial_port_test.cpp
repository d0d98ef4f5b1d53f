#include "floorcast/io/serial_port.hpp"

#include <gtest/gtest.h>
#include <unistd.h>

#include <array>
#include <filesystem>
#include <string>

#include "floorcast/io_testing/fakes.hpp"

namespace floorcast::io {
namespace {

std::vector<std::uint8_t> read_n(ByteStream& s, const Clock& clock, std::size_t n) {
  std::vector<std::uint8_t> got;
  const core::TimePoint deadline = clock.now() + core::seconds(2.0);
  std::array<std::uint8_t, 64> buf{};
  while (got.size() < n && clock.now() < deadline) {
    const std::size_t k =
        s.read(std::span(buf).first(std::min(buf.size(), n - got.size())), deadline);
    got.insert(got.end(), buf.begin(), buf.begin() + long(k));
  }
  return got;
}

TEST(Pty, BytesCrossBothWaysUnchangedInRawMode) {
  SteadyClock clock;
  Pty pty(clock);
  SerialPort port(pty.slave_path(), clock);
  // Bytes a cooked terminal would translate or swallow: CR, LF, ^C, ^D, XON/XOFF, 0xFF.
  const std::vector<std::uint8_t> bytes{0x0D, 0x0A, 0x03, 0x04, 0x11, 0x13, 0xFF, 0x00, 128, 131};
  port.write(bytes);
  EXPECT_EQ(read_n(pty, clock, bytes.size()), bytes);
  pty.write(bytes);
  EXPECT_EQ(read_n(port, clock, bytes.size()), bytes);
}

TEST(Pty, ReadReturnsZeroAtTheDeadline) {
  SteadyClock clock;
  Pty pty(clock);
  SerialPort port(pty.slave_path(), clock);
  std::array<std::uint8_t, 4> buf{};
  const auto t0 = clock.now();
  EXPECT_EQ(port.read(buf, t0 + core::seconds(0.03)), 0u);
  EXPECT_GE(clock.now() - t0, core::seconds(0.025));
  EXPECT_EQ(pty.read(buf, clock.now() + core::seconds(0.02)), 0u);
}

TEST(Pty, FakeClockMeansDoNotWait) {
  testing::FakeClock fake;
  SteadyClock steady;
  Pty pty(steady);
  SerialPort port(pty.slave_path(), fake);
  std::array<std::uint8_t, 4> buf{};
  const auto t0 = steady.now();
  EXPECT_EQ(port.read(buf, fake.now() + core::seconds(10.0)), 0u);
  EXPECT_LT(steady.now() - t0, core::seconds(1.0));
}

TEST(Pty, ClosingTheMasterIsStreamClosedOnTheSlave) {
  SteadyClock clock;
  Pty pty(clock);
  SerialPort port(pty.slave_path(), clock);
  pty.close();
  std::array<std::uint8_t, 4> buf{};
  EXPECT_THROW(port.read(buf, clock.now() + core::seconds(0.5)), StreamClosedError);
  EXPECT_THROW(port.write(buf), StreamClosedError);
  EXPECT_THROW(pty.read(buf, clock.now()), StreamClosedError);
}

TEST(Pty, MasterWithoutPeerWaitsAndDropsWrites) {
  SteadyClock clock;
  Pty pty(clock);
  std::array<std::uint8_t, 4> buf{1, 2, 3, 4};
  EXPECT_NO_THROW(pty.write(buf));
  EXPECT_EQ(pty.read(buf, clock.now() + core::seconds(0.02)), 0u);
}

TEST(Pty, LinkPointsAtTheSlaveAndFollowsANewPty) {
  SteadyClock clock;
  const auto dir =
      std::filesystem::temp_directory_path() / ("fc_pty_" + std::to_string(::getpid()));
  std::filesystem::create_directories(dir);
  const std::string link = (dir / "roomba").string();
  Pty a(clock);
  a.link(link);
  EXPECT_EQ(std::filesystem::read_symlink(link).string(), a.slave_path());
  Pty b(clock);
  b.link(link);
  EXPECT_EQ(std::filesystem::read_symlink(link).string(), b.slave_path());
  SerialPort port(link, clock);  // opens through the link
  const std::vector<std::uint8_t> hello{7, 8, 9};
  b.write(hello);
  EXPECT_EQ(read_n(port, clock, 3), hello);
  std::filesystem::remove_all(dir);
}

TEST(SerialPort, RefusesMissingPathsAndNonTerminalsAndOddBauds) {
  SteadyClock clock;
  try {
    SerialPort p("/nonexistent/ttyUSB9", clock);
    FAIL() << "opened a missing port";
  } catch (const core::Error& e) {
    EXPECT_NE(std::string(e.what()).find("/nonexistent/ttyUSB9"), std::string::npos);
  }
  EXPECT_THROW(SerialPort("/dev/null", clock), core::Error);
  Pty pty(clock);
  EXPECT_THROW(SerialPort(pty.slave_path(), clock, SerialOptions{.baud = 12345}), core::Error);
  EXPECT_NO_THROW(SerialPort(pty.slave_path(), clock, SerialOptions{.baud = 57600}));
}

}  // namespace
}  // namespace floorcast::io
