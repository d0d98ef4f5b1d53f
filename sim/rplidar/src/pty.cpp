#include "floorcast/sim_rplidar/pty.hpp"

#include <fcntl.h>
#include <poll.h>
#include <stdlib.h>
#include <termios.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>

#include "floorcast/core/error.hpp"
#include "floorcast/io/clock.hpp"

namespace floorcast::sim_rplidar {

PtyDevice::PtyDevice(const io::Clock& clock) : clock_(clock) {
  master_ = ::posix_openpt(O_RDWR | O_NOCTTY | O_NONBLOCK | O_CLOEXEC);
  if (master_ < 0) core::fail("pseudo-terminal: posix_openpt: ", std::strerror(errno));
  char name[128];
  if (::grantpt(master_) != 0 || ::unlockpt(master_) != 0 ||
      ::ptsname_r(master_, name, sizeof name) != 0) {
    const int err = errno;
    ::close(master_);
    core::fail("pseudo-terminal: grantpt/unlockpt/ptsname: ", std::strerror(err));
  }
  path_ = name;
  slave_ = ::open(name, O_RDWR | O_NOCTTY | O_NONBLOCK | O_CLOEXEC);
  termios t{};
  if (slave_ < 0 || ::tcgetattr(slave_, &t) != 0) {
    const int err = errno;
    close();
    core::fail("pseudo-terminal: ", name, ": ", std::strerror(err));
  }
  ::cfmakeraw(&t);
  ::tcsetattr(slave_, TCSANOW, &t);
}

PtyDevice::~PtyDevice() { close(); }

void PtyDevice::close() {
  if (slave_ >= 0) ::close(slave_);
  if (master_ >= 0) ::close(master_);
  slave_ = master_ = -1;
}

std::size_t PtyDevice::read(std::span<std::uint8_t> into, core::TimePoint deadline) {
  for (;;) {
    if (master_ < 0) throw io::StreamClosedError("pseudo-terminal: closed");
    const auto n = ::read(master_, into.data(), into.size());
    if (n > 0) return std::size_t(n);
    if (n < 0 && errno == EINTR) continue;
    if (n < 0 && errno != EAGAIN)
      throw io::StreamClosedError(core::str_cat("pseudo-terminal: read: ", std::strerror(errno)));
    const core::Duration wait = io::real_wait(clock_, deadline);
    if (wait <= core::Duration::zero()) return 0;
    pollfd p{master_, POLLIN, 0};
    timespec ts{time_t(wait.count() / 1'000'000'000), long(wait.count() % 1'000'000'000)};
    const int r = ::ppoll(&p, 1, &ts, nullptr);
    if (r == 0) return 0;
    if (r < 0 && errno != EINTR) core::fail("pseudo-terminal: poll: ", std::strerror(errno));
  }
}

void PtyDevice::write(std::span<const std::uint8_t> bytes) {
  if (master_ < 0) throw io::StreamClosedError("pseudo-terminal: closed");
  std::size_t done = 0;
  while (done < bytes.size()) {
    const auto n = ::write(master_, bytes.data() + done, bytes.size() - done);
    if (n > 0) {
      done += std::size_t(n);
    } else if (n < 0 && errno == EINTR) {
      continue;
    } else if (n < 0 && errno == EAGAIN) {
      dropped_ += bytes.size() - done;  // nobody is reading: the line carries them into nothing
      return;
    } else {
      throw io::StreamClosedError(core::str_cat("pseudo-terminal: write: ", std::strerror(errno)));
    }
  }
}

}  // namespace floorcast::sim_rplidar
