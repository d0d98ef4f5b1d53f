#include "floorcast/robot/telemetry_csv.hpp"

#include <fcntl.h>
#include <unistd.h>

#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <string>

#include "floorcast/core/error.hpp"

namespace floorcast::robot {
namespace {
constexpr std::size_t kBufferBytes = 16 * 1024;
constexpr std::size_t kFlushAt = 4 * 1024;  // pending bytes that trigger a write
constexpr std::size_t kMaxRow = 256;        // a row is < 120 bytes; room to spare
}  // namespace

TelemetryCsv::TelemetryCsv(std::filesystem::path target)
    : file_(std::move(target)), buffer_(new char[kBufferBytes]) {
  fd_ = ::open(file_.temp_path().c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0644);
  if (fd_ < 0)
    core::fail(file_.target().string(), ": cannot create ", file_.temp_path().string(), ": ",
               std::strerror(errno));
  used_ = std::size_t(std::snprintf(buffer_.get(), kBufferBytes, "%s\n", kTelemetryHeader));
  flush();
}

TelemetryCsv::~TelemetryCsv() {
  try {
    close();
  } catch (const std::exception& e) {
    std::fprintf(stderr, "floorcast: telemetry: %s\n", e.what());
  }
  if (fd_ >= 0) ::close(fd_);
}

void TelemetryCsv::cycle(double t_s, const CycleTimes& c, bool scan, bool updated, int module) {
  if (closed_) core::fail(file_.target().string(), ": telemetry row after close()");
  if (!std::isfinite(t_s) || !std::isfinite(c.sensors_ms) || !std::isfinite(c.lidar_ms) ||
      !std::isfinite(c.localization_ms) || !std::isfinite(c.navigation_ms) ||
      !std::isfinite(c.total_ms))
    core::fail(file_.target().string(), ": telemetry row ", rows_ + 1, " at t = ", t_s,
               " s has a non-finite time or stage");
  if (kBufferBytes - used_ < kMaxRow) flush();
  const int n = std::snprintf(buffer_.get() + used_, kBufferBytes - used_,
                              "%.4f,%.3f,%.3f,%.3f,%.3f,%.3f,%d,%d,%d\n", t_s, c.sensors_ms,
                              c.lidar_ms, c.localization_ms, c.navigation_ms, c.total_ms,
                              scan ? 1 : 0, updated ? 1 : 0, module);
  if (n < 0 || std::size_t(n) >= kBufferBytes - used_)
    core::fail(file_.target().string(), ": telemetry row ", rows_ + 1, " does not fit ", kMaxRow,
               " bytes");
  used_ += std::size_t(n);
  ++rows_;
  if (used_ >= kFlushAt) flush();
}

void TelemetryCsv::flush() {
  std::size_t done = 0;
  while (done < used_) {
    const ssize_t n = ::write(fd_, buffer_.get() + done, used_ - done);
    if (n < 0) {
      if (errno == EINTR) continue;
      const int err = errno;
      used_ = 0;  // drop what cannot be written rather than retry every cycle
      core::fail(file_.temp_path().string(), ": write failed: ", std::strerror(err));
    }
    done += std::size_t(n);
  }
  used_ = 0;
}

void TelemetryCsv::close() {
  if (closed_) return;
  closed_ = true;
  flush();
  if (::close(fd_) != 0) {
    fd_ = -1;
    core::fail(file_.temp_path().string(), ": close failed: ", std::strerror(errno));
  }
  fd_ = -1;
  file_.commit();
}

}  // namespace floorcast::robot
