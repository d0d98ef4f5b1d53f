#pragma once
// A Roomba as its Open Interface sees it, without I/O or threads, for the tests now and the
// world simulator (issue 12) next: bytes in (receive), bytes out (stream frames and answers),
// wheel motion out (wheel speeds, encoder counts, the true pose), hazards and faults in.
//
// Byte-exact to the OI specification for what it models: the modes off / passive / safe /
// full (opcodes only act in the modes the spec allows; in Safe a cliff or wheel drop drops to
// Passive and stops the wheels, as the Roomba does), Drive 137 with the special radii, Drive
// Direct 145, Sensors 142, Query List 149, Stream 148 every 15 ms, Pause/Resume 150, Song 140,
// Play 141, Stop 173. Encoders count whole 1/508.8 turns of each wheel and wrap at 65536.
#include <cstdint>
#include <optional>
#include <random>
#include <span>
#include <vector>

#include "floorcast/core/pose.hpp"
#include "floorcast/core/time.hpp"
#include "floorcast/roomba/odometry.hpp"
#include "floorcast/roomba/oi.hpp"

namespace floorcast::sim_roomba {

struct RecordedCommand {
  core::TimePoint t;
  roomba::Command command;
};

class OiDevice {
 public:
  explicit OiDevice(roomba::WheelGeometry wheels = {}, std::uint32_t seed = 1);

  // Bytes from the host at time t; answers (Sensors, Query List) are appended to `reply`.
  void receive(std::span<const std::uint8_t> bytes, core::TimePoint t,
               std::vector<std::uint8_t>& reply);
  // Moves the wheels up to t; appends a stream frame to `out` when one is due (every 15 ms).
  void advance(core::TimePoint t, std::vector<std::uint8_t>& out);

  roomba::Mode mode() const { return mode_; }
  double right_mps() const { return right_mps_; }
  double left_mps() const { return left_mps_; }
  // Where the robot really is, integrated from the commanded speeds (unless set_wheel_travel()
  // handed the motion to an external body).
  const core::Pose2& true_pose() const { return pose_; }
  const roomba::Sensors& sensors() const { return sensors_; }
  const std::vector<RecordedCommand>& commands() const { return commands_; }
  // The first command at or after t that stops the motors (Drive 0, Drive Direct 0 0, Stop).
  std::optional<core::TimePoint> first_stop_at_or_after(core::TimePoint t) const;
  bool streaming() const { return streaming_ && !paused_; }

  // ---- hazards in ----
  void set_bumps(bool left, bool right);
  void set_wheel_drops(bool left, bool right);
  void set_cliff(std::size_t i, bool on);  // 0 left, 1 front left, 2 front right, 3 right
  void set_light_bumper(std::uint8_t bits) { sensors_.light_bumper = bits & 0x3F; }
  void set_battery(std::uint16_t voltage_mv, std::uint16_t charge_mah, std::uint16_t capacity_mah);
  // The Roomba leaves Safe/Full by itself (as on the charger): Passive, wheels stopped.
  void drop_to_passive();

  // ---- motion owned by an external body (the world simulator, sim/world) ----
  // How far each wheel has turned since power-on (metres of wheel circumference): what the
  // encoders count from now on. After the first call advance() no longer integrates the
  // commanded speeds itself: the caller moves the robot (slip, walls, lifts) and true_pose()
  // keeps its last value.
  void set_wheel_travel(double left_m, double right_m);
  bool external_motion() const { return external_motion_; }

  // ---- faults on the line ----
  void inject_garbage(std::size_t bytes) { garbage_ += bytes; }
  void inject_bad_checksums(int frames) { bad_checksums_ += frames; }
  // No answers and no frames until t (an OI that hangs, or a battery too low to answer).
  void stall_until(core::TimePoint t) { stalled_until_ = t; }
  // A firmware that ignores Stream 148 (the driver must fall back to Query List 149).
  void ignore_stream(bool on) { ignore_stream_ = on; }

 private:
  void execute(const roomba::Command& c, core::TimePoint t, std::vector<std::uint8_t>& reply);
  void stop_wheels() { right_mps_ = left_mps_ = 0; }
  void safety_check();

  roomba::WheelGeometry wheels_;
  std::mt19937 rng_;
  roomba::CommandDecoder decoder_;
  roomba::Mode mode_ = roomba::Mode::off;
  roomba::Sensors sensors_;
  double right_mps_ = 0, left_mps_ = 0;
  double right_m_ = 0, left_m_ = 0;  // wheel travel since power-on
  bool external_motion_ = false;
  core::Pose2 pose_;
  core::TimePoint last_advance_{};
  bool started_ = false;
  bool streaming_ = false, paused_ = false;
  std::vector<std::uint8_t> stream_ids_;
  core::TimePoint next_frame_{};
  std::size_t garbage_ = 0;
  int bad_checksums_ = 0;
  core::TimePoint stalled_until_{};
  bool ignore_stream_ = false;
  std::vector<RecordedCommand> commands_;
};

}  // namespace floorcast::sim_roomba
