#include "floorcast/sim_roomba/oi_device.hpp"

#include <algorithm>
#include <cmath>

namespace floorcast::sim_roomba {

using roomba::Mode;
namespace op = roomba::opcode;

namespace {
constexpr core::Duration kFramePeriod = std::chrono::milliseconds(15);  // OI spec, Stream 148
constexpr int kMaxFramesBehind = 4;
}  // namespace

OiDevice::OiDevice(roomba::WheelGeometry wheels, std::uint32_t seed) : wheels_(wheels), rng_(seed) {
  wheels_.validate();
  sensors_.voltage_mv = 16000;
  sensors_.current_ma = -300;
  sensors_.charge_mah = 2500;
  sensors_.capacity_mah = 3000;
}

void OiDevice::receive(std::span<const std::uint8_t> bytes, core::TimePoint t,
                       std::vector<std::uint8_t>& reply) {
  if (t < stalled_until_) return;  // a hung OI drops what it is sent
  decoder_.feed(bytes, [&](const roomba::Command& c) {
    commands_.push_back({t, c});
    execute(c, t, reply);
  });
}

void OiDevice::execute(const roomba::Command& c, core::TimePoint t,
                       std::vector<std::uint8_t>& reply) {
  const bool on = mode_ != Mode::off;
  const bool driving = mode_ == Mode::safe || mode_ == Mode::full;
  const double b = wheels_.wheel_base_m;
  switch (c.opcode) {
    case op::kStart:
      mode_ = Mode::passive;
      stop_wheels();
      break;
    case op::kSafe:
    case op::kControl:
      if (on) {
        mode_ = Mode::safe;
        safety_check();
      }
      break;
    case op::kFull:
      if (on) mode_ = Mode::full;
      break;
    case op::kStop:
      mode_ = Mode::off;
      streaming_ = false;
      stop_wheels();
      break;
    case op::kDrive:
      if (driving) {
        const double v = c.velocity_mmps() / 1000.0;
        const int r = c.radius_mm();
        if (r == roomba::kRadiusStraight || r == roomba::kRadiusStraightAlt) {
          right_mps_ = left_mps_ = v;
        } else if (r == roomba::kRadiusTurnCcw) {
          right_mps_ = v;
          left_mps_ = -v;
        } else if (r == roomba::kRadiusTurnCw) {
          right_mps_ = -v;
          left_mps_ = v;
        } else if (r == 0) {
          right_mps_ = left_mps_ = v;  // the firmware drives straight on radius 0
        } else {
          const double R = r / 1000.0;
          right_mps_ = v * (R + b / 2) / R;
          left_mps_ = v * (R - b / 2) / R;
        }
      }
      break;
    case op::kDriveDirect:
      if (driving) {
        right_mps_ = std::clamp(c.right_mmps(), -500, 500) / 1000.0;
        left_mps_ = std::clamp(c.left_mmps(), -500, 500) / 1000.0;
      }
      break;
    case op::kSensors:
    case op::kQueryList: {
      if (!on) break;
      // The OI answers from its state after every command before this one (Start then
      // Sensors 35 in one write reads Passive), not from the last 15 ms tick.
      sensors_.mode = mode_;
      std::vector<std::uint8_t> ids;
      if (c.opcode == op::kSensors)
        ids.push_back(c.data[0]);
      else
        ids.assign(c.data.begin() + 1, c.data.end());
      for (const std::uint8_t id : ids)
        if (roomba::packet_size(id)) roomba::encode_packet(id, sensors_, reply);
      break;
    }
    case op::kStream:
      if (!on || ignore_stream_) break;
      stream_ids_.clear();
      for (std::size_t i = 1; i < c.data.size(); ++i)
        if (roomba::packet_size(c.data[i])) stream_ids_.push_back(c.data[i]);
      streaming_ = !stream_ids_.empty();
      paused_ = false;
      next_frame_ = t + kFramePeriod;
      break;
    case op::kPauseResumeStream:
      if (on) paused_ = c.data[0] == 0;
      break;
    default:
      break;  // Song, Play, LEDs, ...: recorded, nothing to simulate
  }
}

void OiDevice::safety_check() {
  // Safe mode: a cliff or a wheel drop stops the wheels and drops to Passive (OI spec, "Safe").
  const auto& s = sensors_;
  const bool hazard = s.wheel_drop_left || s.wheel_drop_right || s.cliff[0] || s.cliff[1] ||
                      s.cliff[2] || s.cliff[3];
  if (mode_ == Mode::safe && hazard) {
    mode_ = Mode::passive;
    stop_wheels();
  }
}

void OiDevice::advance(core::TimePoint t, std::vector<std::uint8_t>& out) {
  if (!started_) {
    started_ = true;
    last_advance_ = t;
  }
  const double dt = std::max(0.0, core::to_seconds(t - last_advance_));
  last_advance_ = t;
  if (!external_motion_) {
    const double dr = right_mps_ * dt, dl = left_mps_ * dt;
    right_m_ += dr;
    left_m_ += dl;
    const double ds = 0.5 * (dr + dl), dth = (dr - dl) / wheels_.wheel_base_m;
    pose_.x += ds * std::cos(pose_.theta + dth / 2);
    pose_.y += ds * std::sin(pose_.theta + dth / 2);
    pose_.theta = core::wrap_angle(pose_.theta + dth);
  }
  const double m = wheels_.metres_per_count();
  sensors_.left_encoder = std::uint16_t(std::int64_t(std::floor(left_m_ / m)) & 0xFFFF);
  sensors_.right_encoder = std::uint16_t(std::int64_t(std::floor(right_m_ / m)) & 0xFFFF);
  sensors_.current_ma = std::int16_t(right_mps_ != 0 || left_mps_ != 0 ? -1200 : -300);
  sensors_.mode = mode_;

  if (t < stalled_until_ || !streaming_ || paused_ || mode_ == Mode::off) return;
  if (t < next_frame_) return;
  // The frames a late caller missed follow one per call (a scaled clock on a busy machine wakes
  // the pty thread late now and then); far behind (the process was stopped), the schedule
  // starts again from now rather than bursting old frames.
  next_frame_ += kFramePeriod;
  if (next_frame_ + kMaxFramesBehind * kFramePeriod <= t) next_frame_ = t + kFramePeriod;
  for (; garbage_ > 0; --garbage_) out.push_back(std::uint8_t(rng_()));
  const auto frame = roomba::encode_stream_frame(stream_ids_, sensors_);
  out.insert(out.end(), frame.begin(), frame.end());
  if (bad_checksums_ > 0) {
    --bad_checksums_;
    out.back() = std::uint8_t(out.back() + 1);
  }
}

std::optional<core::TimePoint> OiDevice::first_stop_at_or_after(core::TimePoint t) const {
  for (const auto& r : commands_)
    if (r.t >= t && r.command.stops_motors()) return r.t;
  return std::nullopt;
}

void OiDevice::set_wheel_travel(double left_m, double right_m) {
  if (!std::isfinite(left_m) || !std::isfinite(right_m))
    core::fail("sim roomba: wheel travel ", left_m, ", ", right_m, " is not finite");
  external_motion_ = true;
  left_m_ = left_m;
  right_m_ = right_m;
}

void OiDevice::set_bumps(bool left, bool right) {
  sensors_.bump_left = left;
  sensors_.bump_right = right;
}
void OiDevice::set_wheel_drops(bool left, bool right) {
  sensors_.wheel_drop_left = left;
  sensors_.wheel_drop_right = right;
  safety_check();
}
void OiDevice::set_cliff(std::size_t i, bool on) {
  if (i > 3) core::fail("sim roomba: cliff sensor ", i, " outside 0..3");
  sensors_.cliff[i] = on;
  safety_check();
}
void OiDevice::set_battery(std::uint16_t voltage_mv, std::uint16_t charge_mah,
                           std::uint16_t capacity_mah) {
  sensors_.voltage_mv = voltage_mv;
  sensors_.charge_mah = charge_mah;
  sensors_.capacity_mah = capacity_mah;
}
void OiDevice::drop_to_passive() {
  if (mode_ == Mode::safe || mode_ == Mode::full) mode_ = Mode::passive;
  stop_wheels();
}

}  // namespace floorcast::sim_roomba
