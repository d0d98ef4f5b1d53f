#pragma once
// The robot's loop of `floorcast run` (issue 12): one cycle every `period` (100 ms, >= 10 Hz)
// over the seams only — io::Clock, io::ScanSource, io::BaseSource, io::DriveSink, CuePlayer,
// StatusBoard, TelemetrySink, and the run's CSV sinks — so the tests run it on fakes and a
// FakeClock, and `floorcast run` on the Roomba driver, the LIDAR and the jukebox.
//
// A cycle (docs/running.md#the-cycle): the operator's requests; poll the base; take the newest
// scan that has arrived (never waiting for one: a cycle without a scan runs on odometry and
// counts it); the MCL update on every new scan, with the odometry interpolated at the scan's
// stamp; the route follower on the estimate moved to now by odometry; the drive command; cues
// and events; telemetry; the status board a few times a second; the state file every few
// seconds. Nothing is allocated per cycle once the storage has grown (the events of a route's
// milestones, a plan and a module switch allocate; they are not per cycle).
//
// Modules: ModuleTables maps the current module's table and the next one's on the route; at a
// door the cloud is carried into the next frame, at a lift the protocol of the issue's
// contract runs (wait at the door, enter 0.75 m on odometry, ride, re-seed in the destination
// frame, leave 0.75 m on odometry). Lost: the filter's `lost` above `lost_threshold` for
// `lost_scans` scans stops the robot, relocalizes globally in the module (turning on the
// spot) and replans from the new pose.
#include <Eigen/Core>
#include <array>
#include <atomic>
#include <cstdint>
#include <filesystem>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "floorcast/core/pose.hpp"
#include "floorcast/core/time.hpp"
#include "floorcast/io/base.hpp"
#include "floorcast/io/clock.hpp"
#include "floorcast/io/scan.hpp"
#include "floorcast/logs/log.hpp"
#include "floorcast/manifest/building.hpp"
#include "floorcast/mcl/place_search.hpp"
#include "floorcast/nav/follower.hpp"
#include "floorcast/nav/route.hpp"
#include "floorcast/robot/cues.hpp"
#include "floorcast/robot/module_tables.hpp"
#include "floorcast/robot/scan_agreement.hpp"
#include "floorcast/robot/state_file.hpp"
#include "floorcast/robot/status.hpp"
#include "floorcast/robot/telemetry.hpp"

namespace floorcast::robot {

// `--estimate FILE.csv`: one row per cycle once localized (t, module, pose now).
class TrackSink {
 public:
  virtual ~TrackSink() = default;
  virtual void row(double t_s, int module, const core::Pose2& pose) = 0;
};

// `--events FILE.csv`: t, kind (issue 12's list: start, progress, arrived, portal, lift, lost,
// relocalized, relocalizing, low_battery, blocked, no_scan, roomba, stopped, resumed), detail.
class EventSink {
 public:
  virtual ~EventSink() = default;
  virtual void event(double t_s, std::string_view kind, std::string_view detail) = 0;
};

// Every parameter of the loop (docs/parameters.md#run; `--set run.KEY=VALUE`).
struct MissionConfig {
  core::Duration period = std::chrono::milliseconds(100);  // one cycle
  // No scan for this long: the LIDAR is silent; stop until scans come again.
  core::Duration scan_silence = std::chrono::milliseconds(600);
  // Lost: the filter's `lost` (mcl::Estimate::lost, 0..1: how much worse the scans fit than
  // they usually do) above this for `lost_scans` consecutive updates. The fit varies with the
  // place (by 30-40 % at the campus doors, where beams leave the module's map), so this is the
  // slow backstop; the wall check below is the fast one. A person walking past the robot at
  // module 1's x = 23 raised it to 0.60-0.66 in four demo runs out of four, the doors to 0.63:
  // docs/parameters.md#lost has the measurement.
  double lost_threshold = 0.75;
  int lost_scans = 3;
  // An estimate that moves away from where odometry carries the last one by more than this in
  // one update has jumped to another hypothesis (augmented MCL's injection found a better fit,
  // or the best cluster changed): the robot was lost until then, whatever the lost value says
  // (it reads 0 while a blocked robot stands still and the motion gate passes no scan).
  // A pose whose scan passes through walls (robot/scan_agreement.hpp: the share of compared
  // beams measured beyond the map's wall, every beam of every scan) above this share for
  // `through_scans` consecutive scans is lost too, whatever the lost value says; a
  // relocalization whose pose does so at the end of its probation is rejected. On the campus
  // demo a right pose reads 0.6 % (median) and 5 % (99th percentile) and never more than 5 %
  // for 5 scans running; a kidnap 17 m along module 1's corridor of identical offices reads
  // 6-16 % from its first scan on (docs/parameters.md#lost).
  double through_share = 0.05;
  int through_scans = 5;
  double jump_m = 0.5;
  double jump_rad = 0.5235987755982988;  // 30 degrees
  // A converged global localization is accepted only after this many further updates in which
  // the estimate does not jump (jump_m, jump_rad) and, at their end, does not see through walls
  // (through_share). After relocalize_attempts failures in a row (a rejected probation, or a
  // loss within tracked_updates_to_trust updates of an accepted one) the robot gives up, stands
  // still and asks for its pose (event relocalization_failed): a place that looks like several
  // others (a corridor of identical offices) cannot be told apart by turning on the spot.
  int verify_updates = 10;
  int relocalize_attempts = 4;
  int tracked_updates_to_trust = 50;
  // Global localization turns on the spot at this rate: a still robot hands the filter the
  // same scan again and again, and its motion gate (mcl gating.*) lets none through.
  // 1 rad/s turns 5.7 degrees between scans at 10 Hz, past the filter's 5 degree gate, so that
  // every scan updates (the scans are motion-compensated: robot/scan_motion.hpp).
  double relocalize_turn_radps = 1.0;
  // A global localization starts from the first scan by the exhaustive search of
  // mcl/place_search.hpp (the cloud drawn around its best distinct lattice poses) instead of a
  // uniform cloud; search.stride_m = 0 (`run.search_stride_m=0`) turns it off.
  mcl::PlaceSearchConfig search;
  // Start pose (--start) standard deviations.
  double start_sigma_xy_m = 0.1;
  double start_sigma_theta_rad = 0.08726646259971647;  // 5 degrees
  // Resume (--resume): the stored covariance, at least this much.
  double resume_min_sigma_xy_m = 0.05;
  double resume_min_sigma_theta_rad = 0.03490658503988659;  // 2 degrees
  // Lift protocol (issue 12's contract).
  double lift_depth_m = 0.75;  // driven into the car past the door, and back out
  double lift_speed_mps = 0.15;
  double lift_clear_m = 1.0;  // the doorway is open when the nearest return ahead is farther
  double lift_extra_wait_s = 2.0;
  double lift_ride_s_per_floor = 15.0;
  double lift_seed_sigma_xy_m = 0.2;
  double lift_seed_sigma_theta_rad = 0.17453292519943295;  // 10 degrees
  double align_tolerance_rad = 0.05;
  // Announce a low battery once below this share of the capacity.
  double low_battery_fraction = 0.15;
  core::Duration status_period = std::chrono::milliseconds(250);  // the board at 4 Hz
  core::Duration state_period = std::chrono::seconds(2);          // the state file
  int status_particles = 500;  // the most particles a Status carries
  int scan_bins = 360;         // irregular scans are binned to this many bearings
  std::size_t max_beams = 2048;
  nav::FollowerConfig follower;

  void validate() const;
};

// "run.KEY=VALUE" for the keys above (follower.* included: run.max_v_mps ...); throws naming
// the key. The table of keys with units and meaning is mission_config_fields().
void apply_mission_override(MissionConfig& config, std::string_view assignment);
struct MissionField {
  std::string key, unit, meaning;
};
const std::vector<MissionField>& mission_config_fields();

struct MissionParts {
  const io::Clock& clock;
  io::ScanSource& scans;
  io::BaseSource& base;
  io::DriveSink& drive;
  CuePlayer& cues;
  StatusBoard& board;
  TelemetrySink* telemetry = nullptr;
  TrackSink* track = nullptr;
  EventSink* events = nullptr;
  logs::LogWriter* record = nullptr;  // --record: ODOM, SCAN, EST, CMD, MODULE
  std::filesystem::path state_file;   // empty: none
};

struct MissionStats {
  std::uint64_t cycles = 0;
  std::uint64_t scans = 0;           // cycles with a new scan
  std::uint64_t no_scan_cycles = 0;  // cycles without one (they ran on odometry)
  std::uint64_t updates = 0;         // filter updates (past the motion gate)
  std::uint64_t lost_events = 0;
  std::uint64_t replans = 0;  // blockages gone round (a detour or a fresh route)
  std::uint64_t portals = 0, lifts = 0;
  std::uint64_t state_writes = 0;
  double max_cycle_ms = 0;
  double last_switch_ms = 0;
  double max_through_share = 0;  // the highest through-wall share of an accepted tracking pose  //
                                 // the newest door switch (ModuleTables::carry_to)
};

class Mission {
 public:
  Mission(MissionParts parts, const manifest::Building& building, const nav::RouteGraph& graph,
          ModuleTables& tables, MissionConfig config = {});

  // Starting points (also what the console's requests do).
  void start_at(int module, const core::Pose2& pose, const Eigen::Matrix3d& covariance);
  void start_at(int module, const core::Pose2& pose);  // the configured start sigmas
  void start_global(int module);
  void resume_from(const RobotState& state);
  void set_goal(nav::ModulePoint goal);
  void request_stop();
  void request_resume();

  // One cycle. Throws on a fatal error (after commanding a stop).
  void step();
  // Cycles every period until `stop` is set, or arrival when exit_on_arrival.
  void run(const std::atomic<bool>& stop, bool exit_on_arrival);
  // Stops the wheels and writes the state file (the exit path: a signal, an error, the end).
  void shutdown();

  RunState state() const;
  const MissionStats& stats() const { return stats_; }
  // A pose is known (not idle, not relocalizing).
  bool localized() const;
  int module() const { return tables_.current_module(); }
  core::Pose2 pose() const { return pose_now_; }  // the newest cycle's estimate, now
  const Eigen::Matrix3d& covariance() const { return covariance_; }
  double lost() const { return lost_; }
  // The share of the newest update's beams that reach beyond the map's walls at the estimate.
  double through_share() const { return through_; }
  const std::optional<nav::RouteFollower>& route() const { return follower_; }
  const io::DriveCommand& last_command() const { return command_; }
  RobotState robot_state() const;

 private:
  enum class Mode { idle, localizing, ready, driving, lift, lost, arrived };
  enum class LiftPhase { align, wait_door, enter, ride, leave };

  void cycle();
  void take_requests();
  bool take_scan();
  void compensate_scan_motion();
  void localize(bool scan);
  void seed_fresh();
  void navigate(bool scan);
  void drive_route();
  void drive_lift(bool scan);
  bool doorway_clear() const;
  void go_around();
  void cross_door(const std::string& portal_id);
  bool crossed_door_off_route(const core::Pose2& from, const core::Pose2& to);
  void carry_cloud(int to_module, const core::Pose2& change, const std::string& portal_id);
  void enter_lift_wait(const std::string& portal_id);
  void lift_reseed();
  void begin_global(Mode mode);
  void search_places(const core::Pose2& odo);
  void converged();
  void plan_route();
  void on_leg_change();
  void check_walls(const core::Pose2& pose);
  void check_lost(bool updated, double jump_m, double jump_rad);
  void verify(double jump_m, double jump_rad);
  void reject(const char* why);
  void give_up();
  void check_battery();
  void record(bool scan);
  void publish_status();
  void save_state();
  void say(Cue cue, const char* text);
  void event(const char* kind, const char* detail);
  core::Pose2 odometry_at(core::TimePoint t) const;
  double now_s() const { return core::to_seconds(now_); }
  void set_module_record();

  MissionParts parts_;
  const manifest::Building& building_;
  const nav::RouteGraph& graph_;
  ModuleTables& tables_;
  MissionConfig config_;
  MissionStats stats_;

  // Time and devices.
  core::TimePoint now_{}, started_{};
  bool first_cycle_ = true;
  io::BaseState base_;
  bool base_ok_ = false, base_seen_ = false, scan_silent_ = false;
  core::TimePoint last_scan_at_{};
  io::Scan scan_, spare_;
  bool have_scan_ = false;
  // The LIDAR's revolution time, from the stamps of consecutive scans (motion compensation).
  core::TimePoint prev_scan_stamp_{};
  core::Duration revolution_{};
  // The base's recent odometry (a small ring), to read it at a scan's stamp.
  struct OdomSample {
    core::TimePoint t;
    core::Pose2 pose;
  };
  static constexpr std::size_t kOdomRing = 32;
  std::array<OdomSample, kOdomRing> odom_{};
  std::size_t odom_count_ = 0, odom_head_ = 0;
  core::Pose2 odom_now_;

  // Localization.
  Mode mode_ = Mode::idle;
  bool operator_stopped_ = false;
  bool have_pose_ = false;           // a cloud exists in the current module
  bool scan_updates_ = true;         // false inside the lift car: predict only
  bool fresh_cloud_ = false;         // seeded or carried: the filter has no odometry reference yet
  bool odom_pending_ = false;        // seeded before the base gave odometry
  core::Pose2 cloud_odom_;           // the odometry the particles are at
  core::Pose2 est_pose_, est_odom_;  // the newest estimate and the odometry it belongs to
  core::Pose2 pose_now_;
  Eigen::Matrix3d covariance_ = Eigen::Matrix3d::Zero();
  double lost_ = 0;
  int lost_count_ = 0;
  double through_ = 0;
  int through_count_ = 0;
  mcl::SelectedBeams wall_beams_;               // every beam of the scan, for check_walls
  std::vector<std::vector<Opening>> openings_;  // by module id: its portals (the constructor's)
  // Relocalization (Mode::localizing, Mode::lost): a converged cloud on probation.
  bool verifying_ = false;
  int verify_left_ = 0;
  int rejections_ = 0;            // failed relocalizations in a row
  int tracked_since_accept_ = 0;  // updates tracked since the last accepted relocalization
  bool stranded_ = false;         // gave up relocalizing: stands still until given a pose
  bool search_pending_ = false;   // a global localization waits for a scan to search with
  // The tracking's slow average (w_slow) before the last loss, restored as both averages when
  // a relocalization is accepted; unset before the first tracked loss.
  std::optional<double> tracked_fit_;
  // w_slow at the last update with no sign of a loss (no lost, through-wall or jump count): the
  // averages run on while the evidence of a kidnap builds up, and the poor fits of those
  // updates are not the tracking's.
  double clean_fit_ = 0;
  std::optional<mcl::PlaceSearch> search_;  // unset: run.search_stride_m = 0
  bool updated_ = false;

  // Navigation.
  std::optional<nav::ModulePoint> goal_;
  bool started_route_ = false;
  int announced_percent_ = 0;  // the highest progress milestone said for this goal
  std::optional<nav::RouteFollower> follower_;
  nav::FollowerOutput out_;
  io::DriveCommand command_;
  // Lift.
  LiftPhase lift_phase_ = LiftPhase::align;
  std::string lift_portal_;
  double lift_normal_ = 0;  // heading through the door into the car (from-module frame)
  core::Pose2 lift_start_odom_;
  core::TimePoint lift_ride_until_{};
  int lift_clear_scans_ = 0;
  bool battery_warned_ = false;

  // Output pacing and storage.
  core::TimePoint next_status_{}, next_state_{};
  Status status_;
  CycleTimes times_;
  logs::OdometryRecord odom_record_;
  logs::ScanRecord scan_record_;
  core::Pose2 last_record_odom_;
  core::TimePoint last_record_t_{};
  int recorded_module_ = -1;
  std::string last_message_;
  char text_[160] = {};
};

}  // namespace floorcast::robot
