#pragma once
// Real byte streams on file descriptors: a serial port opened by path (the Roomba's FTDI cable,
// the RPLIDAR's CP2102) and the master side of a pseudo-terminal (the simulators' end; the
// driver under test opens the slave path as a SerialPort, exactly as it opens /dev/roomba).
//
// Deadlines are robot time on an io::Clock. On a SteadyClock they become a real poll() timeout
// (SteadyClock::real_time_of); on any other clock (a FakeClock in tests) read() does not wait:
// it returns what is buffered, because time on that clock only moves when the test moves it.
#include <memory>
#include <string>

#include "floorcast/io/byte_stream.hpp"
#include "floorcast/io/clock.hpp"

namespace floorcast::io {

struct SerialOptions {
  int baud =
      115200;  // 115200 (Roomba 500/600, RPLIDAR A1) or 57600 (Roomba 400); also 19200..230400
  bool exclusive = true;  // TIOCEXCL: a second open of the port fails with EBUSY (not for root)
};

// A serial port in raw mode, 8 data bits, no parity, 1 stop bit, no flow control, opened with
// O_NOCTTY | O_NONBLOCK so neither a missing carrier nor a full buffer can hang the caller.
// EIO, ENODEV, ENXIO or a hang-up (POLLHUP/POLLERR: the USB adapter was pulled, the pty master
// closed) throw StreamClosedError; the driver above closes the port and reopens it.
class SerialPort final : public ByteStream {
 public:
  // Throws floorcast::core::Error naming the path and the errno text (ENOENT, EACCES: see
  // docs/hardware.md on the dialout group, EBUSY: another process holds the port).
  SerialPort(std::string path, const Clock& clock, SerialOptions options = {});
  ~SerialPort() override;
  SerialPort(const SerialPort&) = delete;
  SerialPort& operator=(const SerialPort&) = delete;

  std::size_t read(std::span<std::uint8_t> into, core::TimePoint deadline) override;
  void write(std::span<const std::uint8_t> bytes) override;

  const std::string& path() const { return path_; }
  // Discards what the kernel buffered in both directions (stale bytes of a previous run).
  void flush();
  // The RPLIDAR A1's motor is switched by the USB adapter's DTR line (Slamtec SDK: startMotor()
  // clears DTR, stopMotor() sets it). A pseudo-terminal has no modem lines: set_dtr() does
  // nothing there, and has_modem_lines() says so.
  void set_dtr(bool on);
  bool has_modem_lines() const { return modem_lines_; }

 private:
  std::string path_;
  const Clock& clock_;
  int fd_ = -1;
  bool modem_lines_ = false;
};

// A pseudo-terminal pair (posix_openpt, grantpt, unlockpt), the simulators' device end: the
// master is this ByteStream, the slave is a path the code under test opens like a serial port.
// The slave is also held open here and put in raw mode, so the master never sees EIO between
// two clients and no byte is echoed or translated. write() never blocks: what the slave's
// buffer cannot take is dropped and counted, as a UART keeps sending whether anyone reads or
// not (a client's SerialPort flushes what was left waiting when it opens). close() makes the
// slave vanish: its holder sees EIO and POLLHUP, the simulators' "dead port".
class Pty final : public ByteStream {
 public:
  explicit Pty(const Clock& clock);
  ~Pty() override;
  Pty(const Pty&) = delete;
  Pty& operator=(const Pty&) = delete;

  const std::string& slave_path() const { return slave_path_; }
  // Points `link` (a symbolic link, replaced atomically if it exists) at the slave path, as a
  // udev rule points /dev/roomba at /dev/ttyUSB0.
  void link(const std::string& link) const;
  bool is_open() const { return fd_ >= 0; }
  void close();
  // Bytes write() dropped because nobody read the slave.
  std::uint64_t dropped_bytes() const { return dropped_; }

  // Throws StreamClosedError after close().
  std::size_t read(std::span<std::uint8_t> into, core::TimePoint deadline) override;
  void write(std::span<const std::uint8_t> bytes) override;

 private:
  const Clock& clock_;
  int fd_ = -1, slave_fd_ = -1;
  std::string slave_path_;
  std::uint64_t dropped_ = 0;
};

}  // namespace floorcast::io
