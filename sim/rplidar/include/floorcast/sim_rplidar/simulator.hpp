#pragma once
// An RPLIDAR A1 that speaks the protocol's bytes (Slamtec protocol document; the codec is
// floorcast::lidar's) on any io::ByteStream, normally an io::Pty. It answers GET_INFO,
// GET_HEALTH, SCAN, STOP and RESET, and while scanning emits revolutions of measurement nodes at
// scan_hz from a core::RangeSource seen from the pose it is given (a fixed room here, the campus
// table in the world simulator), with Gaussian range noise, no-returns and broken nodes on
// request, and a health error that puts it in "protection stop" until RESET.
//
// Behaviour taken from the protocol document: any new request ends a running scan; in
// protection stop (health status 2) the device does not scan; RESET reboots it (a text banner,
// no descriptor). The motor's DTR line cannot be seen through a pseudo-terminal, so the
// simulated motor always turns.
#include <atomic>
#include <cstdint>
#include <mutex>
#include <optional>
#include <random>
#include <vector>

#include "floorcast/core/pose.hpp"
#include "floorcast/core/range_source.hpp"
#include "floorcast/io/byte_stream.hpp"
#include "floorcast/io/clock.hpp"
#include "floorcast/lidar/protocol.hpp"

namespace floorcast::sim_rplidar {

struct SimOptions {
  lidar::DeviceInfo info = default_info();
  double scan_hz = 5.5;            // revolutions per second (A1 nominal)
  int nodes_per_revolution = 360;  // A1 at 5.5 Hz: ~2000 samples/s
  double max_range_m = 12.0;       // A1 range; beyond it: no return
  double noise_sigma_m = 0.0;      // Gaussian range noise
  double no_return_probability = 0.0;
  double broken_node_probability = 0.0;  // a node sent with its check bit cleared
  std::uint8_t quality = 47;             // of every return (6 bits)
  std::uint64_t seed = 1;
  // A real A1 on a 115200-baud line carries at most 2304 nodes a second; a pseudo-terminal
  // has no baud rate. The world simulator turns this off to serve 360 nodes at 10 Hz (the
  // scans the localization is tuned for) and says so in docs/simulator.md.
  bool limit_to_line_rate = true;
  static lidar::DeviceInfo default_info();
  void validate() const;  // throws floorcast::core::Error naming the field
};

struct SimStats {
  std::uint64_t requests = 0, scans_started = 0, resets = 0, revolutions = 0, nodes = 0,
                broken_nodes = 0;
};

// An axis-aligned rectangular room [x0, x1] x [y0, y1] (metres): the fixed pattern of the
// tests and the CLI. Ranges are capped at max_range_m; 0 from outside the room.
class RectangleRoom final : public core::RangeSource {
 public:
  RectangleRoom(double x0, double y0, double x1, double y1, double max_range_m = 12.0);
  double range_m(core::Vec2 origin, double theta_rad) const override;

 private:
  double x0_, y0_, x1_, y1_, max_;
};

class RplidarSimulator {
 public:
  RplidarSimulator(io::ByteStream& port, const io::Clock& clock, const core::RangeSource& world,
                   SimOptions options = {});

  // Thread-safe: the world simulator moves the LIDAR while run() serves it.
  void set_pose(const core::Pose2& lidar_pose_in_world);
  void inject_health_error(std::uint16_t code);
  void set_faults(double noise_sigma_m, double no_return_probability,
                  double broken_node_probability);
  // A stalled motor (the world's --lidar-silent): no nodes while on, requests still answered;
  // once off, revolutions resume from the next start flag.
  void set_silent(bool on);
  SimStats stats() const;
  bool scanning() const;

  // Answers the requests that arrive before `until` and sends the nodes due by then.
  void step(core::TimePoint until);
  // step() in slices of `tick` until `stop` is set; returns when the port closes.
  void run(const std::atomic<bool>& stop, core::Duration tick = std::chrono::milliseconds(5));

 private:
  void handle(std::uint8_t command);
  void emit_due(core::TimePoint now);
  void append_node(int index_in_revolution);
  void send(std::span<const std::uint8_t> bytes);

  io::ByteStream& port_;
  const io::Clock& clock_;
  const core::RangeSource& world_;
  mutable std::mutex mutex_;
  SimOptions options_;
  core::Pose2 pose_;
  std::optional<std::uint16_t> health_error_;
  bool scanning_ = false;
  bool silent_ = false;
  core::TimePoint scan_start_;
  std::uint64_t emitted_ = 0;  // nodes sent since scan_start_
  double revolution_offset_deg_ = 0.0;
  std::mt19937_64 rng_;
  // Request parsing state: 0 idle, 1 after A5, 2+ skipping a payload (commands >= 0x80).
  int parse_state_ = 0;
  std::size_t skip_ = 0;
  std::vector<std::uint8_t> out_;
  SimStats stats_;
};

}  // namespace floorcast::sim_rplidar
