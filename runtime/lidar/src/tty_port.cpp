#include "floorcast/lidar/tty_port.hpp"

#include <fcntl.h>
#include <poll.h>
#include <sys/ioctl.h>
#include <termios.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>

#include "floorcast/core/error.hpp"

namespace floorcast::lidar {
namespace {

speed_t speed_of(unsigned baud) {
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
      return B0;
  }
}

}  // namespace

core::Duration real_wait(const io::Clock& clock, core::TimePoint deadline) {
  const core::Duration left = deadline - clock.now();
  if (left <= core::Duration::zero()) return core::Duration::zero();
  if (const auto* steady = dynamic_cast<const io::SteadyClock*>(&clock))
    return std::chrono::duration_cast<core::Duration>(steady->real_duration(left));
  return left;
}

TtyPort::TtyPort(const std::filesystem::path& path, const io::Clock& clock, unsigned baud)
    : path_(path), clock_(clock) {
  const speed_t speed = speed_of(baud);
  if (speed == B0)
    core::fail(path.string(), ": baud rate ", baud,
               " is not one of 9600 19200 38400 57600 115200 230400");
  fd_ = ::open(path.c_str(), O_RDWR | O_NOCTTY | O_NONBLOCK | O_CLOEXEC);
  if (fd_ < 0) {
    const int err = errno;
    core::fail(path.string(), ": cannot open: ", std::strerror(err),
               err == EACCES ? " (is the user in the dialout group? docs/hardware.md)" : "");
  }
  if (::ioctl(fd_, TIOCEXCL) != 0 && errno != ENOTTY) {
    const int err = errno;
    ::close(fd_);
    core::fail(path.string(), ": cannot open exclusively: ", std::strerror(err));
  }
  termios t{};
  if (::tcgetattr(fd_, &t) != 0) {
    const int err = errno;
    ::close(fd_);
    core::fail(path.string(), ": not a terminal device: ", std::strerror(err));
  }
  ::cfmakeraw(&t);
  t.c_cflag |= CLOCAL | CREAD;
  t.c_cflag &= ~tcflag_t(CSTOPB | PARENB | CRTSCTS);
  // VMIN 1 with O_NONBLOCK: an empty line reads as EAGAIN, so a read of 0 bytes can only mean
  // a hang-up (with VMIN 0 Linux returns 0 for both).
  t.c_cc[VMIN] = 1;
  t.c_cc[VTIME] = 0;
  ::cfsetispeed(&t, speed);
  ::cfsetospeed(&t, speed);
  if (::tcsetattr(fd_, TCSANOW, &t) != 0) {
    const int err = errno;
    ::close(fd_);
    core::fail(path.string(), ": cannot set raw ", baud, " 8N1: ", std::strerror(err));
  }
  int lines = 0;
  modem_lines_ = ::ioctl(fd_, TIOCMGET, &lines) == 0;
  ::tcflush(fd_, TCIOFLUSH);
}

TtyPort::~TtyPort() {
  if (fd_ >= 0) ::close(fd_);
}

std::size_t TtyPort::read(std::span<std::uint8_t> into, core::TimePoint deadline) {
  for (;;) {
    const auto n = ::read(fd_, into.data(), into.size());
    if (n > 0) return std::size_t(n);
    // Non-blocking and raw: no data is EAGAIN; 0 is end of file, a hung-up terminal (the
    // pty's master closed, the adapter unplugged).
    if (n == 0) throw io::StreamClosedError(path_.string() + ": hang-up");
    if (n < 0 && errno == EINTR) continue;
    if (n < 0 && errno != EAGAIN) {
      if (errno == EIO || errno == ENODEV || errno == ENXIO)
        throw io::StreamClosedError(core::str_cat(path_.string(), ": ", std::strerror(errno)));
      core::fail(path_.string(), ": read: ", std::strerror(errno));
    }
    const core::Duration wait = real_wait(clock_, deadline);
    if (wait <= core::Duration::zero()) return 0;
    pollfd p{fd_, POLLIN, 0};
    timespec ts{time_t(wait.count() / 1'000'000'000), long(wait.count() % 1'000'000'000)};
    const int r = ::ppoll(&p, 1, &ts, nullptr);
    if (r < 0 && errno != EINTR) core::fail(path_.string(), ": poll: ", std::strerror(errno));
    if (r > 0 && (p.revents & POLLNVAL)) throw io::StreamClosedError(path_.string() + ": closed");
    if (r == 0) return 0;
  }
}

void TtyPort::write(std::span<const std::uint8_t> bytes) {
  std::size_t done = 0;
  while (done < bytes.size()) {
    const auto n = ::write(fd_, bytes.data() + done, bytes.size() - done);
    if (n > 0) {
      done += std::size_t(n);
      continue;
    }
    if (n < 0 && errno == EINTR) continue;
    if (n < 0 && errno == EAGAIN) {
      pollfd p{fd_, POLLOUT, 0};
      ::poll(&p, 1, 100);
      continue;
    }
    if (errno == EIO || errno == ENODEV || errno == ENXIO)
      throw io::StreamClosedError(core::str_cat(path_.string(), ": ", std::strerror(errno)));
    core::fail(path_.string(), ": write: ", std::strerror(errno));
  }
}

void TtyPort::set_dtr(bool on) {
  if (!modem_lines_) return;
  int bit = TIOCM_DTR;
  if (::ioctl(fd_, on ? TIOCMBIS : TIOCMBIC, &bit) != 0)
    core::fail(path_.string(), ": cannot ", on ? "set" : "clear", " DTR: ", std::strerror(errno));
}

}  // namespace floorcast::lidar
