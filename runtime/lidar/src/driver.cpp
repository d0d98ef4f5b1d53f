#include "floorcast/lidar/driver.hpp"

#include <algorithm>

#include "floorcast/core/error.hpp"

namespace floorcast::lidar {
namespace {

const char* name_of(Command c) {
  switch (c) {
    case Command::Scan:
      return "SCAN";
    case Command::Stop:
      return "STOP";
    case Command::Reset:
      return "RESET";
    case Command::GetInfo:
      return "GET_INFO";
    case Command::GetHealth:
      return "GET_HEALTH";
  }
  return "?";
}

}  // namespace

RplidarDriver::RplidarDriver(io::ByteStream& port, const io::Clock& clock, DriverOptions options)
    : port_(port), clock_(clock), options_(std::move(options)), assembler_(options_.max_beams) {}

RplidarDriver::~RplidarDriver() {
  try {
    stop();
  } catch (...) {
    // The port may be gone already; there is nothing left to stop.
  }
}

void RplidarDriver::say(const std::string& s) const {
  if (options_.report) options_.report(s);
}

void RplidarDriver::send(Command c) {
  const auto bytes = encode_request(c);
  port_.write(bytes);
}

void RplidarDriver::read_exact(std::span<std::uint8_t> into, core::TimePoint deadline,
                               const char* what) {
  std::size_t got = 0;
  while (got < into.size()) {
    const std::size_t n = port_.read(into.subspan(got), deadline);
    if (n == 0)
      core::fail("RPLIDAR: no answer to ", what, " within ",
                 core::to_seconds(options_.response_timeout), " s (", got, " of ", into.size(),
                 " bytes; is it powered and on this port?)");
    got += n;
  }
}

Descriptor RplidarDriver::read_descriptor(Command c) {
  const core::TimePoint deadline = clock_.now() + options_.response_timeout;
  // Anything before A5 5A is left over (nodes still in flight after a STOP, a boot banner).
  // Read byte by byte, so nothing after the descriptor is taken from the stream here.
  std::array<std::uint8_t, kDescriptorSize> d{};
  std::uint8_t prev = 0, b = 0;
  for (std::size_t skipped = 0;; ++skipped) {
    read_exact({&b, 1}, deadline, name_of(c));
    if (prev == kSyncByte && b == kDescriptorSync2) break;
    prev = b;
    if (skipped > 8192) core::fail("RPLIDAR: no response descriptor to ", name_of(c), " in 8 KiB");
  }
  d[0] = kSyncByte;
  d[1] = kDescriptorSync2;
  read_exact(std::span(d).subspan(2), deadline, name_of(c));
  return decode_descriptor(d);
}

void RplidarDriver::discard_input(core::Duration quiet) {
  std::array<std::uint8_t, 256> sink{};
  // Until the line has been quiet for `quiet`, bounded so a streaming device cannot hold us.
  const core::TimePoint give_up =
      clock_.now() + std::max(quiet * 20, core::Duration(std::chrono::milliseconds(200)));
  while (port_.read(sink, clock_.now() + quiet) > 0 && clock_.now() < give_up) {
  }
  parser_.reset();
}

DeviceInfo RplidarDriver::get_info() {
  if (scanning_) stop();
  send(Command::GetInfo);
  const Descriptor d = read_descriptor(Command::GetInfo);
  if (d != kInfoDescriptor)
    core::fail("RPLIDAR: GET_INFO answered with type ", unsigned(d.type), " length ", d.length,
               " (expected type 4, length 20, single)");
  std::array<std::uint8_t, kInfoSize> p{};
  read_exact(p, clock_.now() + options_.response_timeout, "GET_INFO");
  return decode_info(p);
}

Health RplidarDriver::get_health() {
  if (scanning_) stop();
  send(Command::GetHealth);
  const Descriptor d = read_descriptor(Command::GetHealth);
  if (d != kHealthDescriptor)
    core::fail("RPLIDAR: GET_HEALTH answered with type ", unsigned(d.type), " length ", d.length,
               " (expected type 6, length 3, single)");
  std::array<std::uint8_t, kHealthSize> p{};
  read_exact(p, clock_.now() + options_.response_timeout, "GET_HEALTH");
  return decode_health(p);
}

void RplidarDriver::reset() {
  scanning_ = false;
  send(Command::Reset);
  io::sleep_until(clock_, clock_.now() + options_.reset_settle);
  discard_input(options_.stop_settle);
  assembler_.reset();
}

Health RplidarDriver::ensure_healthy() {
  Health h = get_health();
  if (h.status == HealthStatus::Warning)
    say(core::str_cat("RPLIDAR health: warning, code 0x", std::hex, h.error_code));
  if (h.status != HealthStatus::Error) return h;
  say(core::str_cat("RPLIDAR health: error, code 0x", std::hex, h.error_code, "; resetting"));
  reset();
  h = get_health();
  if (h.status == HealthStatus::Error)
    core::fail("RPLIDAR health: still error after a reset (code 0x", std::hex, h.error_code,
               "): the device is in protection stop; power-cycle it and check the motor");
  say(core::str_cat("RPLIDAR health after reset: ", to_string(h.status)));
  return h;
}

void RplidarDriver::start_scan() {
  ensure_healthy();
  if (options_.set_dtr) options_.set_dtr(false);
  send(Command::Scan);
  const Descriptor d = read_descriptor(Command::Scan);
  if (d != kScanDescriptor)
    core::fail("RPLIDAR: SCAN answered with type ", unsigned(d.type), " length ", d.length,
               " (expected type 0x81, length 5, multiple)");
  parser_.reset();
  assembler_.reset();
  scanning_ = true;
}

void RplidarDriver::stop() {
  const bool was = scanning_;
  scanning_ = false;
  send(Command::Stop);
  if (options_.set_dtr) options_.set_dtr(true);
  if (was) {
    io::sleep_until(clock_, clock_.now() + options_.stop_settle);
    discard_input(options_.stop_settle);
  }
}

bool RplidarDriver::next(core::TimePoint deadline, io::Scan& out) {
  if (!scanning_) {
    start_scan();
    last_revolution_ = clock_.now();
  }
  bool closed = false;
  const auto on_node = [&](const Node& n) { closed |= assembler_.add(n); };
  std::array<std::uint8_t, 256> chunk{};
  while (!closed) {
    const std::size_t n = port_.read(chunk, deadline);
    if (n == 0) {
      if (clock_.now() - last_revolution_ >= options_.scan_silence) {
        say(core::str_cat("RPLIDAR: no revolution for ",
                          core::to_seconds(clock_.now() - last_revolution_),
                          " s; restarting the scan"));
        stop();
      }
      return false;
    }
    parser_.feed(std::span(chunk).first(n), on_node);
  }
  assembler_.take(out);
  last_revolution_ = clock_.now();
  out.stamp = last_revolution_;
  out.sequence = ++sequence_;
  return true;
}

}  // namespace floorcast::lidar
