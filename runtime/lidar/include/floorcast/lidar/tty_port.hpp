#pragma once
// A serial device (or a pseudo-terminal) as an io::ByteStream: raw 8N1 at the given baud
// rate, O_NOCTTY, exclusive (TIOCEXCL), read with a deadline via ppoll(). The RPLIDAR's
// commands and lidar-bridge use it until the runtime's shared io::SerialPort (issue 10, the
// Roomba half) replaces it: the drivers see only io::ByteStream, so the switch is one line in
// each caller.
//
// set_dtr(): the A1's motor is switched by the adapter's DTR line (Slamtec SDK, startMotor()
// clears DTR for the A1, stopMotor() sets it). A pseudo-terminal has no modem lines: there
// set_dtr() does nothing, and says so through has_modem_lines().
#include <filesystem>
#include <string>

#include "floorcast/io/byte_stream.hpp"
#include "floorcast/io/clock.hpp"

namespace floorcast::lidar {

class TtyPort final : public io::ByteStream {
 public:
  // Throws floorcast::core::Error naming the path (missing, busy, permission: "add yourself to the
  // dialout group", docs/hardware.md).
  TtyPort(const std::filesystem::path& path, const io::Clock& clock, unsigned baud = 115200);
  ~TtyPort() override;
  TtyPort(const TtyPort&) = delete;
  TtyPort& operator=(const TtyPort&) = delete;

  std::size_t read(std::span<std::uint8_t> into, core::TimePoint deadline) override;
  void write(std::span<const std::uint8_t> bytes) override;
  void set_dtr(bool on);
  bool has_modem_lines() const { return modem_lines_; }
  const std::filesystem::path& path() const { return path_; }

 private:
  std::filesystem::path path_;
  const io::Clock& clock_;
  int fd_ = -1;
  bool modem_lines_ = false;
};

// The real time to wait for `clock` to reach `deadline` (scaled for a SteadyClock with a
// time scale; robot time taken as real time for other clocks); zero when it has passed.
core::Duration real_wait(const io::Clock& clock, core::TimePoint deadline);

}  // namespace floorcast::lidar
