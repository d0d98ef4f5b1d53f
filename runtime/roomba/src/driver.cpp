#include "floorcast/roomba/driver.hpp"

#include <algorithm>
#include <array>
#include <cmath>

#include "floorcast/io/signals.hpp"

namespace floorcast::roomba {
namespace {

// How long one read waits: short enough that a drive() or a signal is acted on within a few
// milliseconds, long enough not to spin.
constexpr core::Duration kSlice = std::chrono::milliseconds(5);
constexpr core::Duration kQueryTimeout = std::chrono::milliseconds(100);
constexpr std::size_t kMaxEvents = 1000;

int to_mmps(double mps) { return int(std::lround(std::clamp(mps, -0.5, 0.5) * 1000.0)); }

}  // namespace

const char* to_string(DriverEvent::Kind k) {
  using K = DriverEvent::Kind;
  switch (k) {
    case K::opening:
      return "opening";
    case K::open_failed:
      return "open_failed";
    case K::initialising:
      return "initialising";
    case K::mode_confirmed:
      return "mode_confirmed";
    case K::query_fallback:
      return "query_fallback";
    case K::no_answer:
      return "no_answer";
    case K::low_battery:
      return "low_battery";
    case K::passive_drop:
      return "passive_drop";
    case K::hazard_stop:
      return "hazard_stop";
    case K::hazard_cleared:
      return "hazard_cleared";
    case K::watchdog_stop:
      return "watchdog_stop";
    case K::stream_silent:
      return "stream_silent";
    case K::port_closed:
      return "port_closed";
    case K::signal_stop:
      return "signal_stop";
    case K::shut_down:
      return "shut_down";
  }
  return "unknown";
}

void DriverConfig::validate() const {
  if (mode != Mode::safe && mode != Mode::full)
    core::fail("roomba: driver mode must be safe or full");
  wheels.validate();
  if (!(max_wheel_speed_mps > 0 && max_wheel_speed_mps <= 0.5))
    core::fail("roomba: max_wheel_speed_mps ", max_wheel_speed_mps, " outside (0, 0.5]");
  if (!(max_turn_rate_radps > 0)) core::fail("roomba: max_turn_rate_radps must be > 0");
  if (!(max_accel_mps2 > 0)) core::fail("roomba: max_accel_mps2 must be > 0");
  if (watchdog <= core::Duration::zero() || stream_timeout <= core::Duration::zero() ||
      init_timeout <= core::Duration::zero() || reconnect_min <= core::Duration::zero() ||
      reconnect_max < reconnect_min)
    core::fail("roomba: watchdog, stream_timeout, init_timeout and reconnect times must be > 0");
}

Driver::Driver(DriverConfig config, StreamFactory open, const io::Clock& clock,
               std::function<void(const DriverEvent&)> on_event)
    : config_(std::move(config)),
      open_(std::move(open)),
      clock_(clock),
      on_event_(std::move(on_event)),
      odometry_(config_.wheels),
      backoff_(config_.reconnect_min) {
  config_.validate();
  if (!open_) core::fail("roomba: driver needs a port factory");
  last_command_ = clock_.now();
  thread_ = std::thread([this] { run(); });
}

Driver::~Driver() {
  quit_ = true;
  if (thread_.joinable()) thread_.join();
  if (stream_) {
    try {
      send(encode_drive_direct(0, 0));
      send(encode_pause_resume_stream(false));
      send(encode_start());         // Passive: the OI ignores drive commands until Safe again
    } catch (const core::Error&) {  // the port is gone: so are the motors' commands
    }
  }
  report(clock_.now(), DriverEvent::Kind::shut_down);
}

io::BaseState Driver::poll() {
  std::lock_guard lock(mutex_);
  return state_;
}

Sensors Driver::sensors() const {
  std::lock_guard lock(mutex_);
  return sensors_;
}

void Driver::drive(const io::DriveCommand& command) {
  std::lock_guard lock(mutex_);
  target_ = command;
  last_command_ = clock_.now();
}

void Driver::request_safe() {
  std::lock_guard lock(mutex_);
  safe_requested_ = true;
}

void Driver::beep(std::span<const Note> notes) {
  encode_song(0, notes);  // validates now, in the caller's thread
  std::lock_guard lock(mutex_);
  song_.assign(notes.begin(), notes.end());
}

bool Driver::ready() const {
  std::lock_guard lock(mutex_);
  return phase_ == Phase::ready;
}

bool Driver::wait_ready(std::chrono::milliseconds timeout) {
  std::unique_lock lock(mutex_);
  return ready_cv_.wait_for(lock, timeout, [&] { return phase_ == Phase::ready; });
}

std::vector<DriverEvent> Driver::events() const {
  std::lock_guard lock(mutex_);
  return events_;
}

StreamParser::Stats Driver::stream_stats() const {
  std::lock_guard lock(mutex_);
  return stats_;
}

void Driver::report(core::TimePoint t, DriverEvent::Kind kind, std::string detail) {
  DriverEvent e{t, kind, std::move(detail)};
  {
    std::lock_guard lock(mutex_);
    if (events_.size() >= kMaxEvents) events_.erase(events_.begin());
    events_.push_back(e);
  }
  if (on_event_) on_event_(e);
}

void Driver::send(const std::vector<std::uint8_t>& bytes) { stream_->write(bytes); }

void Driver::run() {
  while (!quit_) {
    const core::TimePoint now = clock_.now();
    {
      std::unique_lock lock(mutex_);
      if (io::stop_requested() && phase_ != Phase::halted) {
        phase_ = Phase::halted;
        lock.unlock();
        if (stream_) {
          try {
            send(encode_drive_direct(0, 0));
          } catch (const core::Error&) {
          }
        }
        out_left_ = out_right_ = 0;
        report(now, DriverEvent::Kind::signal_stop);
        continue;
      }
      if (phase_ == Phase::halted) {
        lock.unlock();
        io::sleep_until(clock_, now + kSlice);
        continue;
      }
    }
    if (!stream_) {
      connect(now);
      continue;
    }
    try {
      service(now);
    } catch (const io::StreamClosedError& e) {
      drop_port(clock_.now(), DriverEvent::Kind::port_closed, e.what());
    } catch (const std::exception& e) {  // nothing may end this thread but quit_
      drop_port(clock_.now(), DriverEvent::Kind::port_closed,
                core::str_cat("driver error: ", e.what()));
    }
  }
}

void Driver::connect(core::TimePoint now) {
  if (now < next_attempt_) {
    io::sleep_until(clock_, std::min(next_attempt_, now + kSlice));
    return;
  }
  report(now, DriverEvent::Kind::opening);
  try {
    stream_ = open_();
  } catch (const core::Error& e) {
    next_attempt_ = now + backoff_;
    backoff_ = std::min(backoff_ * 2, config_.reconnect_max);
    report(now, DriverEvent::Kind::open_failed, e.what());
    return;
  }
  try {
    begin_init(now);
  } catch (const io::StreamClosedError& e) {
    drop_port(now, DriverEvent::Kind::port_closed, e.what());
  }
}

void Driver::begin_init(core::TimePoint now) {
  parser_.reset();
  polling_ = false;
  query_buf_.clear();
  odometry_.rebase();
  out_left_ = out_right_ = 0;
  // Start five times: a command a previous run left incomplete (a Drive Direct cut after its
  // opcode waits for 4 data bytes) takes the first ones as its data; one plausible cause of the
  // appendices' "no connection on the next run".
  for (int i = 0; i < 5; ++i) send(encode_start());
  // After a passive drop the driver stays passive across a reconnect: Safe only when asked.
  if (!stay_passive_) send(config_.mode == Mode::full ? encode_full() : encode_safe());
  send(encode_drive_direct(0, 0));
  send(encode_stream(kRuntimePackets));
  parser_.expect_payload_length(
      std::uint8_t(kRuntimePackets.size() + query_response_size(kRuntimePackets)));
  init_deadline_ = now + config_.init_timeout;
  last_frame_ = now;
  {
    std::lock_guard lock(mutex_);
    phase_ = stay_passive_ ? Phase::passive : Phase::awaiting_mode;
  }
  report(now, DriverEvent::Kind::initialising,
         core::str_cat("Start, ", to_string(config_.mode), ", Stream of ", kRuntimePackets.size(),
                       " packets"));
}

void Driver::drop_port(core::TimePoint now, DriverEvent::Kind kind, const std::string& detail) {
  if (stream_) {
    try {
      send(encode_drive_direct(0, 0));
    } catch (const core::Error&) {
    }
  }
  stream_.reset();
  out_left_ = out_right_ = 0;
  {
    std::lock_guard lock(mutex_);
    phase_ = Phase::disconnected;
    state_.valid = false;
  }
  report(now, kind, detail);
  if ((last_voltage_v_ > 0 && last_voltage_v_ < config_.low_battery_v) ||
      (last_fraction_ > 0 && last_fraction_ < 0.05))
    report(now, DriverEvent::Kind::low_battery,
           core::str_cat("the OI stopped answering with the battery at ", last_voltage_v_, " V (",
                         std::lround(last_fraction_ * 100), " %): charge it"));
  next_attempt_ = now + backoff_;
  backoff_ = std::min(backoff_ * 2, config_.reconnect_max);
}

void Driver::service(core::TimePoint now) {
  std::array<std::uint8_t, 256> buf{};
  const std::size_t n = stream_->read(buf, now + kSlice);
  const core::TimePoint t = clock_.now();
  if (polling_) {
    query_buf_.insert(query_buf_.end(), buf.begin(), buf.begin() + std::ptrdiff_t(n));
    const std::size_t want = query_response_size(kRuntimePackets);
    if (query_buf_.size() >= want) {
      std::optional<Sensors> s;
      try {
        s = decode_query_response(kRuntimePackets, std::span(query_buf_).first(want));
      } catch (const core::Error&) {  // misaligned (an OI mode > 3): ask again
      }
      query_buf_.clear();
      if (s) on_sensors(*s, t);
      send(encode_query_list(kRuntimePackets));
      query_sent_ = t;
    } else if (t - query_sent_ > kQueryTimeout) {
      query_buf_.clear();  // a torn answer: ask again
      send(encode_query_list(kRuntimePackets));
      query_sent_ = t;
    }
  } else if (n > 0) {
    parser_.feed(std::span(buf).first(n), [&](const Sensors& s) { on_sensors(s, t); });
  }
  if (!stream_) return;

  Phase phase;
  bool want_safe;
  std::vector<Note> song;
  {
    std::lock_guard lock(mutex_);
    phase = phase_;
    want_safe = safe_requested_;
    safe_requested_ = false;
    song.swap(song_);
    stats_ = parser_.stats();
  }
  if (!song.empty()) {
    send(encode_song(0, song));
    send(encode_play(0));
  }
  if (want_safe && phase == Phase::passive) {
    stay_passive_ = false;
    send(config_.mode == Mode::full ? encode_full() : encode_safe());
    init_deadline_ = t + config_.init_timeout;
    std::lock_guard lock(mutex_);
    phase_ = Phase::awaiting_mode;
  }

  if (phase == Phase::awaiting_mode && t > init_deadline_) {
    if (t - last_frame_ >= config_.init_timeout && !polling_) {
      // No stream frames at all: try Query List before calling the OI silent.
      report(t, DriverEvent::Kind::query_fallback, "no Stream frames within the init timeout");
      send(encode_pause_resume_stream(false));
      send(encode_query_list(kRuntimePackets));
      polling_ = true;
      query_sent_ = t;
      init_deadline_ = t + config_.init_timeout;
      last_frame_ = t;
      return;
    }
    if (t - last_frame_ >= config_.init_timeout) {
      drop_port(t, DriverEvent::Kind::no_answer,
                "the port is open but the OI does not answer (Roomba off or asleep, or a flat "
                "battery: press Clean or put it on the dock)");
      return;
    }
    // Frames come but the mode does not (still Passive: on the charger, or refused).
    drop_port(t, DriverEvent::Kind::no_answer,
              core::str_cat("the OI stays in ", to_string(Mode(state_.oi_mode)), " mode, wanted ",
                            to_string(config_.mode)));
    return;
  }
  if (phase != Phase::awaiting_mode && t - last_frame_ > config_.stream_timeout) {
    drop_port(t, DriverEvent::Kind::stream_silent,
              core::str_cat("no sensor frame for ",
                            std::lround(core::to_seconds(t - last_frame_) * 1000), " ms"));
    return;
  }
  update_wheels(t, false);
}

void Driver::on_sensors(const Sensors& s, core::TimePoint t) {
  last_frame_ = t;
  io::BaseState st;
  st.stamp = t;
  st.valid = true;
  st.hazards.bump_left = s.bump_left;
  st.hazards.bump_right = s.bump_right;
  st.hazards.wheel_drop_left = s.wheel_drop_left;
  st.hazards.wheel_drop_right = s.wheel_drop_right;
  st.hazards.cliff = s.cliff;
  st.hazards.virtual_wall = s.virtual_wall;
  st.hazards.light_bumper = s.light_bumper;
  st.battery.voltage_v = s.voltage_mv / 1000.0;
  st.battery.current_a = s.current_ma / 1000.0;
  st.battery.charge_mah = s.charge_mah;
  st.battery.capacity_mah = s.capacity_mah;
  st.battery.charging_state = s.charging_state;
  st.oi_mode = int(s.mode);
  st.odometry = odometry_.update(s.left_encoder, s.right_encoder, t).pose;
  last_voltage_v_ = st.battery.voltage_v;
  last_fraction_ = st.battery.fraction();

  // Safety first: stop before anyone can read this frame.
  const bool hazard = st.hazards.any_stop();
  if (hazard) update_wheels(t, true);
  if (hazard && !hazard_) report(t, DriverEvent::Kind::hazard_stop, hazard_text(st.hazards));
  if (!hazard && hazard_) report(t, DriverEvent::Kind::hazard_cleared);
  hazard_ = hazard;

  Phase phase;
  {
    std::lock_guard lock(mutex_);
    state_ = st;
    sensors_ = s;
    phase = phase_;
  }
  const bool wanted = s.mode == config_.mode;
  if (phase == Phase::awaiting_mode && wanted) {
    backoff_ = config_.reconnect_min;
    report(t, DriverEvent::Kind::mode_confirmed, to_string(s.mode));  // reported before ready()
    {
      std::lock_guard lock(mutex_);
      phase_ = Phase::ready;
      last_command_ = t;  // the watchdog counts from now, not from before the connection
    }
    ready_cv_.notify_all();
  } else if (phase == Phase::ready && !wanted) {
    {
      std::lock_guard lock(mutex_);
      phase_ = Phase::passive;
    }
    out_left_ = out_right_ = 0;
    stay_passive_ = true;
    report(t, DriverEvent::Kind::passive_drop,
           core::str_cat("the Roomba went to ", to_string(s.mode),
                         " mode by itself; request_safe() re-enters ", to_string(config_.mode)));
  }
  if (st.battery.voltage_v > 0 && st.battery.voltage_v < config_.low_battery_v) {
    if (!low_battery_reported_)
      report(t, DriverEvent::Kind::low_battery,
             core::str_cat("battery at ", st.battery.voltage_v, " V"));
    low_battery_reported_ = true;
  }
}

void Driver::update_wheels(core::TimePoint t, bool force_zero) {
  io::DriveCommand target;
  Phase phase;
  core::TimePoint last_command;
  {
    std::lock_guard lock(mutex_);
    target = target_;
    phase = phase_;
    last_command = last_command_;
  }
  const double dt = std::clamp(core::to_seconds(t - last_wheel_update_), 0.0, 0.1);
  last_wheel_update_ = t;
  double want_r = 0, want_l = 0;
  bool immediate = force_zero || hazard_;
  if (phase == Phase::ready && t - last_command > config_.watchdog) {
    if (!watchdog_fired_ && !target.is_stop()) {
      watchdog_fired_ = true;
      report(t, DriverEvent::Kind::watchdog_stop,
             core::str_cat("no drive command for ",
                           std::lround(core::to_seconds(t - last_command) * 1000), " ms"));
    }
    immediate = true;
  } else if (phase == Phase::ready) {
    watchdog_fired_ = false;
    const double b = config_.wheels.wheel_base_m;
    const double omega =
        std::clamp(target.omega_radps, -config_.max_turn_rate_radps, config_.max_turn_rate_radps);
    want_r = target.v_mps + omega * b / 2;
    want_l = target.v_mps - omega * b / 2;
    // Scale both wheels alike so the curvature survives the speed limit.
    const double peak = std::max(std::abs(want_r), std::abs(want_l));
    if (peak > config_.max_wheel_speed_mps) {
      want_r *= config_.max_wheel_speed_mps / peak;
      want_l *= config_.max_wheel_speed_mps / peak;
    }
  } else {
    immediate = true;  // not driving in any other phase
  }
  if (immediate) {
    want_r = want_l = 0;
  } else {
    // Acceleration limit, again scaled alike on both wheels.
    const double dr = want_r - out_right_, dl = want_l - out_left_;
    const double step = config_.max_accel_mps2 * dt;
    const double big = std::max(std::abs(dr), std::abs(dl));
    if (big > step && big > 0) {
      want_r = out_right_ + dr * step / big;
      want_l = out_left_ + dl * step / big;
    }
  }
  const int r = to_mmps(want_r), l = to_mmps(want_l);
  if (r != to_mmps(out_right_) || l != to_mmps(out_left_) ||
      (immediate && (out_right_ != 0 || out_left_ != 0))) {
    if (phase == Phase::ready || immediate) send(encode_drive_direct(r, l));
  }
  out_right_ = r / 1000.0;
  out_left_ = l / 1000.0;
}

std::string hazard_text(const io::Hazards& h) {
  std::string s;
  auto add = [&](bool on, const char* what) {
    if (!on) return;
    if (!s.empty()) s += ", ";
    s += what;
  };
  add(h.bump_left, "bump left");
  add(h.bump_right, "bump right");
  add(h.wheel_drop_left, "wheel drop left");
  add(h.wheel_drop_right, "wheel drop right");
  add(h.cliff[0], "cliff left");
  add(h.cliff[1], "cliff front left");
  add(h.cliff[2], "cliff front right");
  add(h.cliff[3], "cliff right");
  return s;
}

}  // namespace floorcast::roomba
