#pragma once
// The Roomba driver: opens the port through a factory, brings the OI to Safe (or Full) mode,
// confirms the mode from packet 35, streams the runtime's packets (Stream 148; Query List 149
// when the stream does not come), and turns them into io::BaseState; drive() becomes Drive
// Direct wheel speeds within the model's and the configured limits.
//
// It runs its I/O on its own thread. The robot loop (issue 12) calls poll() and drive(), which
// only take a mutex for a copy, so the loop never blocks on the serial line; and the safety
// reactions below need a reader that keeps up with the 15 ms sensor frames whatever the loop
// is doing (a slow scan match, a stuck caller, an exception unwinding through it).
//
// Safety belongs here, not to the callers:
// - a bump, wheel drop or cliff in a frame sends Drive Direct 0 0 before the frame's values are
//   published, whatever was asked; motion resumes when the hazard is gone and the caller still
//   asks for it;
// - the motors are stopped on every way out: the destructor (so an exception unwinding through
//   the owner), SIGINT/SIGTERM once io::install_stop_signals() was called (floorcast/io/signals.hpp; the
//   I/O thread checks the flag every few milliseconds and stops the motors for good), the watchdog (no drive()
//   for `watchdog`), a silent stream (`stream_timeout`) and a closed port;
// - a drop to Passive mode by the Roomba itself (cliff, wheel drop, charger) is reported and
//   Safe is re-entered only when request_safe() asks for it (a reconnect in between keeps the
//   OI in Passive).
// A dead or vanished port (StreamClosedError, or no frame for `stream_timeout`) is closed and
// reopened through the factory with doubling back-off, re-initialised, and every step reported.
#include <atomic>
#include <condition_variable>
#include <functional>
#include <memory>
#include <mutex>
#include <optional>
#include <string>
#include <thread>
#include <vector>

#include "floorcast/io/base.hpp"
#include "floorcast/io/byte_stream.hpp"
#include "floorcast/io/clock.hpp"
#include "floorcast/roomba/odometry.hpp"
#include "floorcast/roomba/oi.hpp"

namespace floorcast::roomba {

struct DriverConfig {
  Mode mode = Mode::safe;            // safe or full (Full disables the Roomba's own cliff stop)
  WheelGeometry wheels;              // docs/hardware.md, per model
  double max_wheel_speed_mps = 0.5;  // <= 0.5 (OI limit)
  double max_turn_rate_radps = 4.0;  // curvature limit of drive(): |omega|
  double max_accel_mps2 = 1.0;       // per wheel, speeding up and slowing down
  core::Duration watchdog = core::seconds(0.5);        // no drive() for this long: stop
  core::Duration stream_timeout = core::seconds(0.2);  // no sensor frame for this long: port dead
  core::Duration init_timeout = core::seconds(1.0);    // Start .. mode confirmed in packet 35
  core::Duration reconnect_min = core::seconds(0.1);   // back-off, doubling up to reconnect_max
  core::Duration reconnect_max = core::seconds(2.0);
  double low_battery_v = 13.0;  // below this, a silent OI is reported as a low battery
  void validate() const;
};

struct DriverEvent {
  enum class Kind {
    opening,         // trying the port
    open_failed,     // the factory threw (detail: why)
    initialising,    // Start, mode, Stream sent
    mode_confirmed,  // packet 35 shows the wanted mode: driving allowed
    query_fallback,  // no stream frames; polling with Query List 149
    no_answer,       // the port is open but the OI does not answer
    low_battery,     // ... and the battery was low when it last answered (or is now)
    passive_drop,    // the Roomba left Safe/Full by itself
    hazard_stop,     // bump / wheel drop / cliff: wheels stopped
    hazard_cleared,
    watchdog_stop,  // no drive() for `watchdog`
    stream_silent,  // no frame for `stream_timeout`
    port_closed,    // StreamClosedError (detail: why)
    signal_stop,    // SIGINT/SIGTERM seen
    shut_down,      // destructor: motors stopped, OI left in Passive
  };
  core::TimePoint t;
  Kind kind;
  std::string detail;
};
const char* to_string(DriverEvent::Kind k);

// Opens the port afresh (same path, or a udev symlink that follows the device); throws
// floorcast::core::Error when it cannot.
using StreamFactory = std::function<std::unique_ptr<io::ByteStream>()>;

class Driver final : public io::BaseSource, public io::DriveSink {
 public:
  Driver(DriverConfig config, StreamFactory open, const io::Clock& clock,
         std::function<void(const DriverEvent&)> on_event = {});
  ~Driver() override;  // stops the motors, leaves the OI in Passive, joins the thread
  Driver(const Driver&) = delete;
  Driver& operator=(const Driver&) = delete;

  io::BaseState poll() override;
  // The raw values of the newest frame (encoder counts, millivolts), for the status command.
  Sensors sensors() const;
  void drive(const io::DriveCommand& command) override;

  // After a passive_drop: send Safe (or Full) again and wait for packet 35 to confirm it.
  void request_safe();
  // Song 140 + Play 141 on song slot 0.
  void beep(std::span<const Note> notes);
  // True once the mode is confirmed and no passive drop is pending: drive() moves the wheels.
  bool ready() const;
  // Waits (real time, on a condition variable) until ready() or the timeout.
  bool wait_ready(std::chrono::milliseconds timeout);
  std::vector<DriverEvent> events() const;
  StreamParser::Stats stream_stats() const;

 private:
  enum class Phase { disconnected, awaiting_mode, ready, passive, halted };
  void run();
  void connect(core::TimePoint now);
  void service(core::TimePoint now);
  void on_sensors(const Sensors& s, core::TimePoint now);
  void update_wheels(core::TimePoint now, bool force_zero);
  void send(const std::vector<std::uint8_t>& bytes);
  void drop_port(core::TimePoint now, DriverEvent::Kind kind, const std::string& detail);
  void report(core::TimePoint t, DriverEvent::Kind kind, std::string detail = {});
  void begin_init(core::TimePoint now);

  const DriverConfig config_;
  const StreamFactory open_;
  const io::Clock& clock_;
  const std::function<void(const DriverEvent&)> on_event_;

  // Shared with callers, under mutex_.
  mutable std::mutex mutex_;
  std::condition_variable ready_cv_;
  io::BaseState state_;
  Sensors sensors_;
  io::DriveCommand target_;
  core::TimePoint last_command_{};
  bool safe_requested_ = false;
  std::vector<Note> song_;
  std::vector<DriverEvent> events_;
  Phase phase_ = Phase::disconnected;
  StreamParser::Stats stats_;

  // The I/O thread's own.
  std::unique_ptr<io::ByteStream> stream_;
  StreamParser parser_;
  WheelOdometry odometry_;
  double out_right_ = 0, out_left_ = 0;  // wheel speeds sent last, m/s
  core::TimePoint last_wheel_update_{};
  core::TimePoint last_frame_{};
  core::TimePoint init_deadline_{};
  core::TimePoint next_attempt_{};
  core::Duration backoff_;
  bool polling_ = false;  // Query List fallback
  std::vector<std::uint8_t> query_buf_;
  core::TimePoint query_sent_{};
  bool hazard_ = false, watchdog_fired_ = false, low_battery_reported_ = false;
  bool stay_passive_ = false;  // a passive drop not yet answered by request_safe()
  double last_voltage_v_ = 0, last_fraction_ = 0;
  std::atomic<bool> quit_{false};
  std::thread thread_;
};

// "bump left, cliff right": the hazards that are set, for events and the status command.
std::string hazard_text(const io::Hazards& h);

}  // namespace floorcast::roomba
