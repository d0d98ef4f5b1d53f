#include "floorcast/io/serial_port.hpp"
// EAGAIN == EWOULDBLOCK on Linux (g++ -Wlogical-op refuses the pair).

#include <fcntl.h>
#include <poll.h>
#include <sys/ioctl.h>
#include <termios.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <chrono>
#include <cstdio>
#include <cstring>
#include <filesystem>

namespace floorcast::io {
namespace {

// The poll() timeout, in milliseconds rounded up, that waits until `clock` reads `deadline`;
// 0 for clocks that are not the machine's (see the header).
int timeout_ms(const Clock& clock, core::TimePoint deadline) {
  const auto* steady = dynamic_cast<const SteadyClock*>(&clock);
  if (steady == nullptr) return 0;
  const auto left = steady->real_time_of(deadline) - std::chrono::steady_clock::now();
  if (left <= std::chrono::steady_clock::duration::zero()) return 0;
  const auto ms = std::chrono::ceil<std::chrono::milliseconds>(left).count();
  return int(std::min<long long>(ms, 60'000));
}

bool is_gone(int err) { return err == EIO || err == ENODEV || err == ENXIO || err == EPIPE; }

speed_t speed_of(int baud, const std::string& path) {
  switch (baud) {
    case 9600:
      return B9600;
    case 19200:
      return B19200;
    case 38400:
      return B38400;
    case 57600:
      return B57600;
    case 115200:
      return B115200;
    case 230400:
      return B230400;
    default:
      core::fail(path, ": baud rate ", baud,
                 " unsupported (9600, 19200, 38400, 57600, 115200, 230400)");
  }
}

// Waits for `events` on fd until the deadline; returns the revents (0: timed out).
short wait_for(int fd, short events, int timeout, const std::string& what) {
  for (;;) {
    pollfd p{fd, events, 0};
    const int r = ::poll(&p, 1, timeout);
    if (r > 0) return p.revents;
    if (r == 0) return 0;
    if (errno != EINTR)
      throw StreamClosedError(core::str_cat(what, ": poll: ", std::strerror(errno)));
  }
}

// Writes all bytes to a non-blocking fd; a device that takes nothing for a second is dead.
void write_all(int fd, std::span<const std::uint8_t> bytes, const std::string& what) {
  std::size_t done = 0;
  while (done < bytes.size()) {
    const ssize_t n = ::write(fd, bytes.data() + done, bytes.size() - done);
    if (n > 0) {
      done += std::size_t(n);
      continue;
    }
    if (n < 0 && errno == EINTR) continue;
    if (n < 0 && errno == EAGAIN) {
      const short ev = wait_for(fd, POLLOUT, 1000, what);
      if (ev == 0) throw StreamClosedError(core::str_cat(what, ": write stalled for 1 s"));
      if (ev & (POLLHUP | POLLERR | POLLNVAL))
        throw StreamClosedError(core::str_cat(what, ": hung up"));
      continue;
    }
    throw StreamClosedError(core::str_cat(what, ": write: ", std::strerror(errno)));
  }
}

}  // namespace

SerialPort::SerialPort(std::string path, const Clock& clock, SerialOptions options)
    : path_(std::move(path)), clock_(clock) {
  const speed_t speed = speed_of(options.baud, path_);
  fd_ = ::open(path_.c_str(), O_RDWR | O_NOCTTY | O_NONBLOCK | O_CLOEXEC);
  if (fd_ < 0) {
    const int err = errno;
    core::fail(path_, ": cannot open: ", std::strerror(err),
               err == EACCES ? " (is the user in the dialout group? docs/hardware.md)" : "",
               err == EBUSY ? " (another process holds it)" : "");
  }
  try {
    if (!::isatty(fd_)) core::fail(path_, ": not a terminal device");
    if (options.exclusive && ::ioctl(fd_, TIOCEXCL) != 0)
      core::fail(path_, ": TIOCEXCL: ", std::strerror(errno));
    termios t{};
    if (::tcgetattr(fd_, &t) != 0) core::fail(path_, ": tcgetattr: ", std::strerror(errno));
    ::cfmakeraw(&t);  // no echo, no line editing, no CR/LF mapping, 8 bits
    t.c_cflag &= ~tcflag_t(CSTOPB | PARENB | CRTSCTS);  // 1 stop bit, no parity, no RTS/CTS
    t.c_cflag |= CLOCAL | CREAD;  // ignore the modem lines, enable the receiver
    t.c_iflag &= ~tcflag_t(IXON | IXOFF | IXANY);
    t.c_cc[VMIN] = 0;
    t.c_cc[VTIME] = 0;
    if (::cfsetispeed(&t, speed) != 0 || ::cfsetospeed(&t, speed) != 0)
      core::fail(path_, ": cannot set ", options.baud, " baud");
    if (::tcsetattr(fd_, TCSANOW, &t) != 0)
      core::fail(path_, ": tcsetattr: ", std::strerror(errno));
    int lines = 0;
    modem_lines_ = ::ioctl(fd_, TIOCMGET, &lines) == 0;
    flush();
  } catch (...) {
    ::close(fd_);
    throw;
  }
}

SerialPort::~SerialPort() {
  if (fd_ >= 0) {
    ::ioctl(fd_, TIOCNXCL);  // so a process that inherits nothing can open the port again
    ::close(fd_);
  }
}

void SerialPort::flush() { ::tcflush(fd_, TCIOFLUSH); }

void SerialPort::set_dtr(bool on) {
  if (!modem_lines_) return;
  int bit = TIOCM_DTR;
  if (::ioctl(fd_, on ? TIOCMBIS : TIOCMBIC, &bit) != 0)
    core::fail(path_, ": cannot ", on ? "set" : "clear", " DTR: ", std::strerror(errno));
}

std::size_t SerialPort::read(std::span<std::uint8_t> into, core::TimePoint deadline) {
  if (into.empty()) return 0;
  bool readable_but_empty = false;
  for (;;) {
    const ssize_t n = ::read(fd_, into.data(), into.size());
    if (n > 0) return std::size_t(n);
    // A raw tty with VMIN = VTIME = 0 returns 0 for "nothing yet"; a hang-up shows in poll().
    if (n < 0 && errno == EINTR) continue;
    if (n < 0 && errno != EAGAIN) {
      if (is_gone(errno)) throw StreamClosedError(core::str_cat(path_, ": ", std::strerror(errno)));
      throw StreamClosedError(core::str_cat(path_, ": read: ", std::strerror(errno)));
    }
    // Nothing was buffered, so a hang-up now is the device gone; so is "readable" twice with
    // nothing to read (end of file on a tty whose other side closed).
    if (readable_but_empty)
      throw StreamClosedError(core::str_cat(path_, ": end of file (device gone)"));
    const int timeout = timeout_ms(clock_, deadline);
    const short ev = wait_for(fd_, POLLIN, timeout, path_);
    if (ev & (POLLHUP | POLLERR | POLLNVAL))
      throw StreamClosedError(core::str_cat(path_, ": hung up (device gone)"));
    if (ev == 0) return 0;
    readable_but_empty = n == 0;
  }
}

void SerialPort::write(std::span<const std::uint8_t> bytes) { write_all(fd_, bytes, path_); }

Pty::Pty(const Clock& clock) : clock_(clock) {
  fd_ = ::posix_openpt(O_RDWR | O_NOCTTY | O_NONBLOCK | O_CLOEXEC);
  if (fd_ < 0) core::fail("pty: posix_openpt: ", std::strerror(errno));
  char name[128];
  if (::grantpt(fd_) != 0 || ::unlockpt(fd_) != 0 || ::ptsname_r(fd_, name, sizeof name) != 0) {
    const int err = errno;
    ::close(fd_);
    core::fail("pty: grantpt/unlockpt/ptsname: ", std::strerror(err));
  }
  slave_path_ = name;
  slave_fd_ = ::open(name, O_RDWR | O_NOCTTY | O_NONBLOCK | O_CLOEXEC);
  termios t{};
  if (slave_fd_ < 0 || ::tcgetattr(slave_fd_, &t) != 0) {
    const int err = errno;
    close();
    core::fail("pty: ", name, ": ", std::strerror(err));
  }
  ::cfmakeraw(&t);
  ::tcsetattr(slave_fd_, TCSANOW, &t);
}

Pty::~Pty() { close(); }

void Pty::close() {
  if (slave_fd_ >= 0) ::close(slave_fd_);
  if (fd_ >= 0) ::close(fd_);
  fd_ = slave_fd_ = -1;
}

void Pty::link(const std::string& link) const {
  namespace fs = std::filesystem;
  const std::string tmp = link + ".tmp";
  std::error_code ec;
  fs::remove(tmp, ec);
  fs::create_symlink(slave_path_, tmp, ec);
  if (ec) core::fail(link, ": cannot create a symbolic link to ", slave_path_, ": ", ec.message());
  if (std::rename(tmp.c_str(), link.c_str()) != 0)
    core::fail(link, ": cannot rename ", tmp, ": ", std::strerror(errno));
}

std::size_t Pty::read(std::span<std::uint8_t> into, core::TimePoint deadline) {
  if (fd_ < 0) throw StreamClosedError("pty: closed");
  if (into.empty()) return 0;
  for (;;) {
    const ssize_t n = ::read(fd_, into.data(), into.size());
    if (n > 0) return std::size_t(n);
    if (n < 0 && errno == EINTR) continue;
    if (n < 0 && errno != EAGAIN)
      throw StreamClosedError(core::str_cat("pty ", slave_path_, ": read: ", std::strerror(errno)));
    const short ev = wait_for(fd_, POLLIN, timeout_ms(clock_, deadline), slave_path_);
    if (ev == 0) return 0;
  }
}

void Pty::write(std::span<const std::uint8_t> bytes) {
  if (fd_ < 0) throw StreamClosedError("pty: closed");
  std::size_t done = 0;
  while (done < bytes.size()) {
    const ssize_t n = ::write(fd_, bytes.data() + done, bytes.size() - done);
    if (n > 0) {
      done += std::size_t(n);
    } else if (n < 0 && errno == EINTR) {
      continue;
    } else if (n < 0 && errno == EAGAIN) {
      dropped_ += bytes.size() - done;  // nobody is reading: the line carries them into nothing
      return;
    } else {
      throw StreamClosedError(
          core::str_cat("pty ", slave_path_, ": write: ", std::strerror(errno)));
    }
  }
}

}  // namespace floorcast::io
