#include "floorcast/lidar/reconnecting.hpp"

#include <algorithm>
#include <cmath>

#include "floorcast/core/error.hpp"

namespace floorcast::lidar {
namespace {
double tenths(core::Duration d) { return std::round(core::to_seconds(d) * 10.0) / 10.0; }
}  // namespace

void ReconnectOptions::validate() const {
  if (!(backoff_min > core::Duration::zero() && backoff_max >= backoff_min))
    core::fail("lidar reconnect: back-off ", core::to_seconds(backoff_min), " .. ",
               core::to_seconds(backoff_max), " s: expected 0 < min <= max");
  if (!(report_interval > core::Duration::zero()))
    core::fail("lidar reconnect: report_interval ", core::to_seconds(report_interval),
               " s: expected > 0");
}

ReconnectingLidar::ReconnectingLidar(LidarPortFactory factory, const io::Clock& clock,
                                     DriverOptions driver, ReconnectOptions options)
    : factory_(std::move(factory)),
      clock_(clock),
      driver_options_(std::move(driver)),
      options_(std::move(options)),
      backoff_(options_.backoff_min) {
  options_.validate();
  if (!factory_) core::fail("lidar reconnect: no port factory");
}

ReconnectingLidar::~ReconnectingLidar() {
  driver_.reset();  // its destructor stops the scan and the motor, on the port still open
  port_ = {};
}

void ReconnectingLidar::say(const std::string& s) const {
  if (driver_options_.report) driver_options_.report(s);
}

void ReconnectingLidar::open_and_start() {
  driver_.reset();
  port_ = factory_();
  DriverOptions d = driver_options_;
  d.set_dtr = port_.set_dtr;
  driver_ = std::make_unique<RplidarDriver>(*port_.stream, clock_, d);
}

DeviceInfo ReconnectingLidar::connect() {
  open_and_start();
  return driver_->get_info();
}

void ReconnectingLidar::lost(const std::string& why) {
  // Nothing can be sent on a port that is gone: drop the driver without its STOP (its
  // destructor swallows the failure) and close the port.
  driver_.reset();
  port_ = {};
  if (!gone_) {
    gone_ = true;
    gone_since_ = clock_.now();
    last_report_ = gone_since_;
    attempts_ = unreported_ = 0;
    backoff_ = options_.backoff_min;
    say(core::str_cat("RPLIDAR on ", options_.port_name, " lost (", why,
                      "); closed it, reopening with back-off from ",
                      core::to_seconds(options_.backoff_min), " s"));
  }
  retry_at_ = clock_.now() + backoff_;
}

bool ReconnectingLidar::next(core::TimePoint deadline, io::Scan& out) {
  if (!driver_ && !gone_) open_and_start();  // never connected: as connect(), errors thrown
  if (!driver_) {
    if (clock_.now() < retry_at_) {
      io::sleep_until(clock_, std::min(deadline, retry_at_));
      if (clock_.now() < retry_at_) return false;
    }
    ++attempts_;
    try {
      open_and_start();
      say(core::str_cat("RPLIDAR on ", options_.port_name, ": port open again after ",
                        tenths(clock_.now() - gone_since_), " s (attempt ", attempts_, "); RESET"));
      driver_->reset();
      const Health h = driver_->ensure_healthy();
      // SCAN is the driver's next(), which times the silence from it.
      say(core::str_cat("RPLIDAR health ", to_string(h.status), "; scanning again"));
      gone_ = false;
      ++reconnects_;
      backoff_ = options_.backoff_min;
    } catch (const core::Error& e) {
      driver_.reset();
      port_ = {};
      last_error_ = e.what();
      ++unreported_;
      const core::TimePoint now = clock_.now();
      if (unreported_ == 1 && attempts_ == 1) {
        say(core::str_cat("RPLIDAR on ", options_.port_name, " not back yet: ", last_error_));
        unreported_ = 0;
      } else if (now - last_report_ >= options_.report_interval) {
        say(core::str_cat("RPLIDAR on ", options_.port_name, " still gone after ",
                          tenths(now - gone_since_), " s (", unreported_,
                          " more attempts; last: ", last_error_, "); retrying every ",
                          core::to_seconds(std::min(2 * backoff_, options_.backoff_max)), " s"));
        unreported_ = 0;
        last_report_ = now;
      }
      backoff_ = std::min(2 * backoff_, options_.backoff_max);
      retry_at_ = now + backoff_;
      return false;
    }
  }
  try {
    if (driver_->next(deadline, out)) return true;
    return false;
  } catch (const io::StreamClosedError& e) {
    lost(e.what());
  } catch (const core::Error& e) {
    // A silent device (the driver stopped after scan_silence) whose restart got no answer, or
    // a protection stop a reset did not clear: as good as gone, whatever the port says; the
    // reopen resets it again.
    lost(e.what());
  }
  return false;
}

}  // namespace floorcast::lidar
