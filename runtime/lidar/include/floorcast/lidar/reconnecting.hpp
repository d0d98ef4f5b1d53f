#pragma once
// The RPLIDAR behind a port that may vanish (the USB cable pulled, the adapter reset): an
// io::ScanSource that owns the port and the driver, and when the port fails (StreamClosedError:
// EIO, ENODEV, hang-up) or the device stops answering (no revolution for scan_silence and then
// no answer to the health check), closes it and reopens it through a factory with doubling
// back-off: the same path, or a udev symlink that follows the device (docs/hardware.md). Each
// reopen re-runs the start sequence (RESET, GET_HEALTH with its reset on an error, SCAN), and
// every step is reported; while the device stays gone the failed attempts are reported at most
// once per report_interval, with the count in between.
#include <functional>
#include <memory>
#include <optional>
#include <string>

#include "floorcast/io/byte_stream.hpp"
#include "floorcast/io/clock.hpp"
#include "floorcast/io/scan.hpp"
#include "floorcast/lidar/driver.hpp"

namespace floorcast::lidar {

struct LidarPort {
  std::unique_ptr<io::ByteStream> stream;
  std::function<void(bool dtr)> set_dtr;  // the A1's motor line; empty: none (a pty)
};
// Opens the port (throws floorcast::core::Error when it cannot, e.g. the node is absent).
using LidarPortFactory = std::function<LidarPort()>;

struct ReconnectOptions {
  core::Duration backoff_min = core::seconds(0.1);  // first retry; doubles up to backoff_max
  core::Duration backoff_max = core::seconds(5.0);
  core::Duration report_interval = core::seconds(5.0);  // "still gone" at most this often
  std::string port_name;                                // for the messages (e.g. /dev/rplidar)
  void validate() const;
};

class ReconnectingLidar final : public io::ScanSource {
 public:
  // driver.set_dtr is replaced by each opened port's; driver.report receives every message.
  ReconnectingLidar(LidarPortFactory factory, const io::Clock& clock, DriverOptions driver,
                    ReconnectOptions options = {});
  ~ReconnectingLidar() override;  // stops the scan and the motor when connected
  ReconnectingLidar(const ReconnectingLidar&) = delete;
  ReconnectingLidar& operator=(const ReconnectingLidar&) = delete;

  // Opens the port now and returns the device's info; throws on failure (a wrong path at start
  // is the user's to fix, not to wait out).
  DeviceInfo connect();
  // The next revolution; false when there is none by `deadline`, also while the device is
  // gone (then it waits out the back-off, never past `deadline`). Once connected it never
  // throws: a lost port, a silent device and a protection stop that a reset did not clear are
  // all closed and reopened. Before the first connection it opens the port as connect() does.
  bool next(core::TimePoint deadline, io::Scan& out) override;

  bool connected() const { return driver_ != nullptr; }
  int reconnects() const { return reconnects_; }  // successful reopens after a loss

 private:
  void open_and_start();
  void lost(const std::string& why);
  void say(const std::string& s) const;

  LidarPortFactory factory_;
  const io::Clock& clock_;
  DriverOptions driver_options_;
  ReconnectOptions options_;
  LidarPort port_;
  std::unique_ptr<RplidarDriver> driver_;
  bool gone_ = false;  // lost after a connection; reopening
  core::TimePoint retry_at_{}, gone_since_{}, last_report_{};
  core::Duration backoff_{};
  int attempts_ = 0, unreported_ = 0, reconnects_ = 0;
  std::string last_error_;
};

}  // namespace floorcast::lidar
