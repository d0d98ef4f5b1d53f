#include "floorcast/sim_rplidar/simulator.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <numbers>

#include "floorcast/core/error.hpp"

namespace floorcast::sim_rplidar {

lidar::DeviceInfo SimOptions::default_info() {
  lidar::DeviceInfo info;
  info.model = 0x18;  // A1M8
  info.firmware_major = 1;
  info.firmware_minor = 29;
  info.hardware = 7;
  for (std::size_t i = 0; i < info.serial.size(); ++i) info.serial[i] = std::uint8_t(0x10 + i);
  return info;
}

void SimOptions::validate() const {
  if (!(scan_hz > 0.5 && scan_hz <= 20.0))
    core::fail("rplidar sim: scan_hz ", scan_hz, " (expected 0.5..20)");
  if (nodes_per_revolution < 1 || nodes_per_revolution > 4000)
    core::fail("rplidar sim: nodes_per_revolution ", nodes_per_revolution, " (expected 1..4000)");
  // 5 bytes a node at 115200 baud 8N1: the line carries at most 2304 nodes a second.
  if (limit_to_line_rate &&
      scan_hz * nodes_per_revolution > lidar::kLineBytesPerSecond / lidar::kNodeSize)
    core::fail("rplidar sim: ", scan_hz * nodes_per_revolution,
               " nodes/s is more than 115200 baud carries (2304)");
  if (!(max_range_m > 0.0 && max_range_m <= 16.0))
    core::fail("rplidar sim: max_range_m ", max_range_m,
               " (expected (0, 16]: q2 millimetres in 16 bits)");
  if (!(noise_sigma_m >= 0.0))
    core::fail("rplidar sim: noise_sigma_m ", noise_sigma_m, " (expected >= 0)");
  for (const double p : {no_return_probability, broken_node_probability})
    if (!(p >= 0.0 && p <= 1.0)) core::fail("rplidar sim: probability ", p, " (expected 0..1)");
  if (quality > 63) core::fail("rplidar sim: quality ", unsigned(quality), " (expected 0..63)");
}

RectangleRoom::RectangleRoom(double x0, double y0, double x1, double y1, double max_range_m)
    : x0_(x0), y0_(y0), x1_(x1), y1_(y1), max_(max_range_m) {
  if (!(x1 > x0 && y1 > y0 && max_range_m > 0))
    core::fail("rectangle room: [", x0, ", ", x1, "] x [", y0, ", ", y1, "] is empty");
}

double RectangleRoom::range_m(core::Vec2 p, double theta) const {
  if (p.x <= x0_ || p.x >= x1_ || p.y <= y0_ || p.y >= y1_) return 0.0;
  const double c = std::cos(theta), s = std::sin(theta);
  double t = std::numeric_limits<double>::infinity();
  if (c > 0) t = std::min(t, (x1_ - p.x) / c);
  if (c < 0) t = std::min(t, (x0_ - p.x) / c);
  if (s > 0) t = std::min(t, (y1_ - p.y) / s);
  if (s < 0) t = std::min(t, (y0_ - p.y) / s);
  return std::min(t, max_);
}

RplidarSimulator::RplidarSimulator(io::ByteStream& port, const io::Clock& clock,
                                   const core::RangeSource& world, SimOptions options)
    : port_(port), clock_(clock), world_(world), options_(options), rng_(options.seed) {
  options_.validate();
  out_.reserve(4096);
}

void RplidarSimulator::set_pose(const core::Pose2& p) {
  std::lock_guard lock(mutex_);
  pose_ = p;
}

void RplidarSimulator::inject_health_error(std::uint16_t code) {
  std::lock_guard lock(mutex_);
  health_error_ = code;
  scanning_ = false;  // protection stop
}

void RplidarSimulator::set_faults(double noise, double no_return, double broken) {
  std::lock_guard lock(mutex_);
  SimOptions o = options_;
  o.noise_sigma_m = noise;
  o.no_return_probability = no_return;
  o.broken_node_probability = broken;
  o.validate();
  options_ = o;
}

void RplidarSimulator::set_silent(bool on) {
  std::lock_guard lock(mutex_);
  silent_ = on;
}

SimStats RplidarSimulator::stats() const {
  std::lock_guard lock(mutex_);
  return stats_;
}

bool RplidarSimulator::scanning() const {
  std::lock_guard lock(mutex_);
  return scanning_;
}

void RplidarSimulator::send(std::span<const std::uint8_t> bytes) {
  out_.insert(out_.end(), bytes.begin(), bytes.end());
}

void RplidarSimulator::handle(std::uint8_t command) {
  ++stats_.requests;
  // "A new request ends the current scan" (protocol document, SCAN).
  scanning_ = false;
  switch (lidar::Command(command)) {
    case lidar::Command::GetInfo:
      send(lidar::encode_descriptor(lidar::kInfoDescriptor));
      send(lidar::encode_info(options_.info));
      break;
    case lidar::Command::GetHealth: {
      send(lidar::encode_descriptor(lidar::kHealthDescriptor));
      const lidar::Health h = health_error_
                                  ? lidar::Health{lidar::HealthStatus::Error, *health_error_}
                                  : lidar::Health{lidar::HealthStatus::Good, 0};
      send(lidar::encode_health(h));
      break;
    }
    case lidar::Command::Scan:
      if (health_error_) break;  // protection stop: no scan until RESET
      send(lidar::encode_descriptor(lidar::kScanDescriptor));
      scanning_ = true;
      scan_start_ = clock_.now();
      emitted_ = 0;
      ++stats_.scans_started;
      break;
    case lidar::Command::Stop:
      break;
    case lidar::Command::Reset: {
      ++stats_.resets;
      health_error_.reset();
      static constexpr char kBanner[] =
          "RP LIDAR System.\r\nFirmware Ver 1.29 - rtm, HW Ver 7\r\nModel: 18\r\n";
      send({reinterpret_cast<const std::uint8_t*>(kBanner), sizeof kBanner - 1});
      break;
    }
    default:
      break;  // unknown commands are ignored, as by the device
  }
}

void RplidarSimulator::append_node(int j) {
  const int n = options_.nodes_per_revolution;
  if (j == 0) {
    // Each revolution samples at slightly different angles, as the real unit does.
    revolution_offset_deg_ = std::uniform_real_distribution<double>(0.0, 360.0 / n)(rng_);
    ++stats_.revolutions;
  }
  const double angle_cw_deg = revolution_offset_deg_ + j * 360.0 / n;
  lidar::Node node;
  node.start = j == 0;
  node.angle_q6 =
      std::uint16_t(std::min<long>(std::lround(angle_cw_deg * 64.0), lidar::kFullTurnQ6 - 1));
  // The range at the angle the node reports (1/64 degree), clockwise -> LIDAR frame.
  const double bearing = -node.angle_q6 * std::numbers::pi / (180.0 * 64.0);
  double r = world_.range_m(pose_.position(), pose_.theta + bearing);
  if (options_.noise_sigma_m > 0 && r > 0)
    r += std::normal_distribution<double>(0.0, options_.noise_sigma_m)(rng_);
  const bool lost =
      options_.no_return_probability > 0 &&
      std::uniform_real_distribution<double>(0.0, 1.0)(rng_) < options_.no_return_probability;
  if (lost || !(r > 0.0) || r >= options_.max_range_m) {
    node.distance_q2 = 0;
    node.quality = 0;
  } else {
    node.distance_q2 = std::uint16_t(std::lround(r * 4000.0));
    node.quality = options_.quality;
  }
  auto bytes = lidar::encode_node(node);
  if (options_.broken_node_probability > 0 &&
      std::uniform_real_distribution<double>(0.0, 1.0)(rng_) < options_.broken_node_probability) {
    bytes[1] &= 0xFE;  // check bit cleared: the receiver must resynchronise
    ++stats_.broken_nodes;
  }
  send(bytes);
  ++stats_.nodes;
}

void RplidarSimulator::emit_due(core::TimePoint now) {
  if (!scanning_ || silent_) return;
  const double rate = options_.scan_hz * options_.nodes_per_revolution;
  const auto due = std::uint64_t(std::max(0.0, core::to_seconds(now - scan_start_) * rate));
  // Far behind (the process was stopped): resume from now rather than burst.
  if (due > emitted_ + std::uint64_t(options_.nodes_per_revolution)) {
    emitted_ = due - (due % std::uint64_t(options_.nodes_per_revolution));
  }
  while (emitted_ < due) {
    append_node(int(emitted_ % std::uint64_t(options_.nodes_per_revolution)));
    ++emitted_;
  }
}

void RplidarSimulator::step(core::TimePoint until) {
  std::array<std::uint8_t, 64> in{};
  const std::size_t n = port_.read(in, until);
  std::lock_guard lock(mutex_);
  out_.clear();
  for (std::size_t i = 0; i < n; ++i) {
    const std::uint8_t b = in[i];
    if (parse_state_ == 0) {
      if (b == lidar::kSyncByte) parse_state_ = 1;
    } else if (parse_state_ == 1) {
      if (b & 0x80) {  // a request with a payload: size, payload, checksum follow
        parse_state_ = 2;
      } else {
        handle(b);
        parse_state_ = 0;
      }
    } else if (parse_state_ == 2) {
      skip_ = std::size_t(b) + 1;
      parse_state_ = 3;
    } else if (--skip_ == 0) {
      parse_state_ = 0;
    }
  }
  emit_due(clock_.now());
  if (!out_.empty()) port_.write(out_);
}

void RplidarSimulator::run(const std::atomic<bool>& stop, core::Duration tick) {
  try {
    while (!stop.load()) step(clock_.now() + tick);
  } catch (const io::StreamClosedError&) {
    // The port is gone: the device is unplugged.
  }
}

}  // namespace floorcast::sim_rplidar
