#pragma once
// The mobile base seen from the loop: BaseSource::poll() for what it senses (wheel odometry,
// hazards, battery), DriveSink::drive() for what it is told. The Roomba driver implements both;
// so do the log replay and the fakes.
#include <array>
#include <cstdint>

#include "floorcast/core/pose.hpp"
#include "floorcast/core/time.hpp"

namespace floorcast::io {

struct Hazards {
  bool bump_left = false, bump_right = false;
  bool wheel_drop_left = false, wheel_drop_right = false;
  std::array<bool, 4> cliff{};  // left, front left, front right, right
  bool virtual_wall = false;
  std::uint8_t light_bumper = 0;  // bit field of the 600 series' six light bumpers; 0 elsewhere

  bool bumped() const { return bump_left || bump_right; }
  bool any_stop() const {  // what makes the driver stop the wheels whatever it was asked
    return bump_left || bump_right || wheel_drop_left || wheel_drop_right || cliff[0] || cliff[1] ||
           cliff[2] || cliff[3];
  }
};

struct Battery {
  double charge_mah = 0.0;
  double capacity_mah = 0.0;
  double voltage_v = 0.0;
  double current_a = 0.0;  // negative while discharging
  int charging_state = 0;  // OI packet 21: 0 not charging .. 5 fault
  double fraction() const { return capacity_mah > 0 ? charge_mah / capacity_mah : 0.0; }
};

// One sample of the base. odometry: the base's dead-reckoned pose in its odometry frame (x
// forward, y left at power-on or reset; metres, radians), integrated from wheel encoders.
struct BaseState {
  core::TimePoint stamp;
  bool valid = false;  // false: nothing has been received yet (or the link is down)
  core::Pose2 odometry;
  Hazards hazards;
  Battery battery;
  int oi_mode = 0;  // OI packet 35: 0 off, 1 passive, 2 safe, 3 full; 0 for bases without one
};

class BaseSource {
 public:
  virtual ~BaseSource() = default;
  // The newest state; never blocks.
  virtual BaseState poll() = 0;
};

// A motion request in the robot frame: forward speed and turn rate. The driver converts it to
// its protocol (Roomba: Drive Direct wheel speeds) and clamps it to the base's limits.
struct DriveCommand {
  double v_mps = 0.0;
  double omega_radps = 0.0;
  static DriveCommand stop() { return {}; }
  bool is_stop() const { return v_mps == 0.0 && omega_radps == 0.0; }
};

class DriveSink {
 public:
  virtual ~DriveSink() = default;
  virtual void drive(const DriveCommand& command) = 0;
};

}  // namespace floorcast::io
