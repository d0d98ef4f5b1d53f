#pragma once
// Test fixture of the run loop: a synthetic building of two 6 x 4 m rooms side by side (module
// 0 and module 1, a 1 m door between them, a box in each room so that no pose looks like
// another), their ray tables written to a temporary floors directory, the route graph over
// hand-made meshes, and a FakeWorld: the robot's true pose integrating the drive commands
// exactly (unicycle arcs) on a FakeClock, exact odometry, and scans cast from the true pose in
// the whole building (GridDdaCaster) every scan period with a little range noise.
#include <Eigen/Core>
#include <cmath>
#include <map>
#include <memory>
#include <numbers>
#include <optional>
#include <random>
#include <string>
#include <vector>

#include "floorcast/io_testing/fakes.hpp"
#include "floorcast/manifest/building.hpp"
#include "floorcast/mcl_testing/test_table.hpp"
#include "floorcast/nav/route.hpp"
#include "floorcast/nav_testing/fixtures.hpp"
#include "floorcast/replay_testing/table_file.hpp"
#include "floorcast/robot/cues.hpp"
#include "floorcast/robot/mission.hpp"
#include "floorcast/robot/module_tables.hpp"
#include "floorcast/robot/telemetry.hpp"
#include "floorcast/testing/testing.hpp"

namespace floorcast::robot::testing {

using mcl::testing::SyntheticGrid;

constexpr double kRes = 0.1;        // grid and table cell (m)
constexpr double kMaxRange = 12.0;  // m
constexpr double kModule1X = 5.5;   // module 1's frame origin in the building frame (m)

// The building frame: x in [0, 12], y in [0, 4]; outer walls, a wall at x in [6.0, 6.1) with
// a door y in [1.5, 2.5], a box in each room.
inline SyntheticGrid world_grid() {
  SyntheticGrid g(40, 120, kRes);
  g.border();
  g.box(0, 60, 39, 60);
  for (int r = 15; r < 25; ++r) g.set(r, 60, false);
  g.box(28, 20, 32, 24);  // module 0: x [2.0, 2.5), y [2.8, 3.3)
  g.box(7, 90, 11, 95);   // module 1: x [9.0, 9.6), y [0.7, 1.2)
  return g;
}

// Columns [c0, c1) of the world as one module's grid (its frame's origin at column c0).
inline SyntheticGrid crop(const SyntheticGrid& w, int c0, int c1) {
  SyntheticGrid g(w.geometry.rows(), c1 - c0, kRes);
  for (int r = 0; r < w.geometry.rows(); ++r)
    for (int c = c0; c < c1; ++c) g.set(r, c - c0, w.occ(r, c));
  return g;
}

struct Site {
  floorcast::testing::TempDir dir;
  SyntheticGrid world = world_grid();
  std::vector<SyntheticGrid> grids;
  manifest::Building building;
  std::unique_ptr<nav::RouteGraph> graph;

  Site() {
    grids.push_back(crop(world, 0, 66));    // module 0: building x [0, 6.6)
    grids.push_back(crop(world, 55, 120));  // module 1: building x [5.5, 12)
    for (int id = 0; id < 2; ++id) {
      const mcl::testing::InMemoryTable t(grids[std::size_t(id)], 360, kMaxRange);
      std::filesystem::create_directories(dir / ("0" + std::to_string(id)));
      replay::testing::write_table_file(dir / ("0" + std::to_string(id)) / "rays.h5", t);
      manifest::ModuleSpec m;
      m.id = id;
      m.floor = 0;
      m.building_offset_m = id == 0 ? core::Vec2{0, 0} : core::Vec2{kModule1X, 0};
      building.modules.push_back(m);
    }
    building.portals.push_back({"d01",
                                artifacts::PortalKind::Door,
                                {0, {6.05, 1.5}, {6.05, 2.5}},
                                {1, {6.05 - kModule1X, 1.5}, {6.05 - kModule1X, 2.5}}});
    // Meshes of 0.2 m cells, 0.3 m clear of the walls, holes around the boxes.
    std::map<int, std::shared_ptr<const nav::MeshPlanner>> planners;
    planners[0] = std::make_shared<const nav::MeshPlanner>(
        nav_testing::grid_mesh(27, 17, 0.2, {{7, 11, 11, 15}}, {0.3, 0.3}, 1, 0));
    planners[1] = std::make_shared<const nav::MeshPlanner>(
        nav_testing::grid_mesh(27, 17, 0.2, {{12, 1, 17, 5}}, {0.8, 0.3}, 2, 1));
    graph = std::make_unique<nav::RouteGraph>(building, planners);
  }
  std::filesystem::path floors() const { return dir.path(); }
  // A module-frame pose in the building frame and back.
  static core::Pose2 to_building(int module, const core::Pose2& p) {
    return {p.x + (module == 1 ? kModule1X : 0.0), p.y, p.theta};
  }
};

// Two floors of one 6 x 4 m room each (modules 0 and 1, the same frame), joined by a lift
// whose door is the gap x in [2.5, 3.5] of the top wall (y = 3.9..4.0); the car (x in
// [2.4, 3.6], y in [4.0, 5.2]) exists in the world but in neither map.
struct LiftSite {
  floorcast::testing::TempDir dir;
  SyntheticGrid world = floor_world(0), upper = floor_world(1);
  manifest::Building building;
  std::unique_ptr<nav::RouteGraph> graph;

  static SyntheticGrid floor_world(int floor) {
    SyntheticGrid g(54, 60, kRes);
    g.border();
    g.box(39, 0, 53, 59);  // the top wall and the solid beyond it ...
    for (int r = 40; r < 52; ++r)
      for (int c = 24; c < 36; ++c) g.set(r, c, false);  // ... but the car
    for (int c = 25; c < 35; ++c) g.set(39, c, false);   // and its door
    if (floor == 0)
      g.box(10, 10, 14, 14);
    else
      g.box(20, 40, 24, 45);
    return g;
  }
  LiftSite() {
    for (int id = 0; id < 2; ++id) {
      const SyntheticGrid& w = id == 0 ? world : upper;
      SyntheticGrid map(40, 60, kRes);  // the room only: the car is in no map
      for (int r = 0; r < 40; ++r)
        for (int c = 0; c < 60; ++c) map.set(r, c, w.occ(r, c));
      const mcl::testing::InMemoryTable t(map, 360, kMaxRange);
      std::filesystem::create_directories(dir / ("0" + std::to_string(id)));
      replay::testing::write_table_file(dir / ("0" + std::to_string(id)) / "rays.h5", t);
      manifest::ModuleSpec m;
      m.id = id;
      m.floor = id;
      building.modules.push_back(m);
    }
    building.portals.push_back({"l01",
                                artifacts::PortalKind::Lift,
                                {0, {2.5, 3.95}, {3.5, 3.95}},
                                {1, {2.5, 3.95}, {3.5, 3.95}}});
    std::map<int, std::shared_ptr<const nav::MeshPlanner>> planners;
    planners[0] = std::make_shared<const nav::MeshPlanner>(
        nav_testing::grid_mesh(27, 17, 0.2, {{3, 3, 6, 6}}, {0.3, 0.3}, 1, 0));
    planners[1] = std::make_shared<const nav::MeshPlanner>(
        nav_testing::grid_mesh(27, 17, 0.2, {{18, 8, 22, 11}}, {0.3, 0.3}, 2, 1));
    graph = std::make_unique<nav::RouteGraph>(building, planners);
  }
  std::filesystem::path floors() const { return dir.path(); }
};

// The robot's world on a FakeClock: base (odometry exact), drive sink, LIDAR.
class FakeWorld final : public io::BaseSource, public io::DriveSink, public io::ScanSource {
 public:
  FakeWorld(const SyntheticGrid& world, io::testing::FakeClock& clock, core::Pose2 truth)
      : clock_(clock), truth_(truth), pending_(360) {
    casters_.push_back(mcl::testing::exact_caster(world, kMaxRange));
    next_scan_ = clock_.now() + scan_period;
    last_ = clock_.now();
  }

  // A lift car (issue 12's protocol as the world simulator runs it): the robot is inside when
  // its centre is at least 0.5 m past the door line y = door_y and within x0..x1; once inside
  // with the wheels stopped for 1 s, after ride_s it is on the other floor, same place.
  struct Lift {
    double door_y, x0, x1, ride_s;
  };
  void add_floor(const SyntheticGrid& g) {
    casters_.push_back(mcl::testing::exact_caster(g, kMaxRange));
  }
  std::optional<Lift> lift;
  int floor() const { return floor_; }
  int rides = 0;

  core::Duration scan_period = std::chrono::milliseconds(200);
  double range_sd_m = 0.01;
  // Scans are not produced in [silent_from, silent_to).
  core::TimePoint silent_from{core::Duration::max()}, silent_to{core::Duration::max()};
  bool base_valid = true;
  // The base keeps its last drive command and ignores new ones (a Roomba in Safe mode whose
  // serial port has vanished).
  bool deaf = false;
  std::vector<io::DriveCommand> commands;  // reserved by the test when it counts allocations
  bool keep_commands = true;

  const core::Pose2& truth() const { return truth_; }
  void kidnap(const core::Pose2& to) {
    advance_to(clock_.now());
    truth_ = to;
  }

  io::BaseState poll() override {
    advance_to(clock_.now());
    io::BaseState s;
    s.stamp = clock_.now();
    s.valid = base_valid;
    s.odometry = odom_;
    s.battery.capacity_mah = 3000;
    s.battery.charge_mah = 2500;
    return s;
  }
  void drive(const io::DriveCommand& c) override {
    advance_to(clock_.now());
    if (!deaf) command_ = c;
    if (keep_commands) commands.push_back(c);
  }
  bool next(core::TimePoint, io::Scan& out) override {
    advance_to(clock_.now());
    if (!have_pending_) return false;
    have_pending_ = false;
    std::swap(out, pending_);
    return true;
  }

 private:
  static void arc(core::Pose2& p, double v, double w, double dt) {
    const double th = p.theta;
    if (std::abs(w) < 1e-9) {
      p.x += v * dt * std::cos(th);
      p.y += v * dt * std::sin(th);
    } else {
      p.x += v / w * (std::sin(th + w * dt) - std::sin(th));
      p.y -= v / w * (std::cos(th + w * dt) - std::cos(th));
      p.theta = core::wrap_angle(th + w * dt);
    }
  }
  // The truth and the odometry move alike (a kidnap moves only the truth).
  void integrate(double dt) {
    arc(truth_, command_.v_mps, command_.omega_radps, dt);
    arc(odom_, command_.v_mps, command_.omega_radps, dt);
  }
  void advance_to(core::TimePoint t) {
    while (next_scan_ <= t) {
      integrate(core::to_seconds(next_scan_ - last_));
      last_ = next_scan_;
      if (!(next_scan_ >= silent_from && next_scan_ < silent_to)) cast(next_scan_);
      next_scan_ += scan_period;
    }
    if (t > last_) integrate(core::to_seconds(t - last_));
    last_ = std::max(last_, t);
    ride(t);
  }
  void ride(core::TimePoint t) {
    if (!lift) return;
    const bool inside =
        truth_.y >= lift->door_y + 0.5 && truth_.x >= lift->x0 && truth_.x <= lift->x1;
    const bool still = command_.is_stop();
    if (riding_) {
      if (t >= arrive_at_) {
        riding_ = false;
        floor_ = (floor_ + 1) % int(casters_.size());
        ++rides;
      }
      return;
    }
    if (!(inside && still)) {
      still_since_.reset();
      return;
    }
    if (!still_since_) still_since_ = t;
    if (t - *still_since_ >= std::chrono::seconds(1)) {
      riding_ = true;
      still_since_.reset();
      arrive_at_ = t + core::Duration(std::int64_t(lift->ride_s * 1e9));
    }
  }
  void cast(core::TimePoint at) {
    pending_.clear();
    constexpr int n = 360;
    const double inc = 2 * std::numbers::pi / n;
    for (int i = 0; i < n; ++i) {
      double r = casters_[std::size_t(floor_)].range_m(truth_.position(), truth_.theta + i * inc);
      if (r >= kMaxRange)
        r = 0;
      else
        r += range_sd_m * noise_(rng_);
      pending_.push(float(i * inc), float(std::max(r, 0.0)));
    }
    pending_.uniform = io::UniformBearings{0.0, inc};
    pending_.stamp = at;
    pending_.sequence = ++sequence_;
    have_pending_ = true;
  }

  io::testing::FakeClock& clock_;
  std::vector<casters::GridDdaCaster> casters_;
  int floor_ = 0;
  bool riding_ = false;
  std::optional<core::TimePoint> still_since_;
  core::TimePoint arrive_at_{};
  core::Pose2 truth_, odom_;  // odometry frame: x forward, y left at the start
  io::DriveCommand command_;
  core::TimePoint last_{}, next_scan_{};
  io::Scan pending_;
  bool have_pending_ = false;
  std::uint32_t sequence_ = 0;
  std::mt19937 rng_{7};
  std::normal_distribution<double> noise_{0.0, 1.0};
};

class CountingCues final : public CuePlayer {
 public:
  void play(Cue cue, const std::string&) override {
    if (count < kMax) played[std::size_t(count)] = cue;
    ++count;
  }
  bool heard(Cue cue) const {
    for (int i = 0; i < std::min(count, kMax); ++i)
      if (played[std::size_t(i)] == cue) return true;
    return false;
  }
  static constexpr int kMax = 64;
  std::array<Cue, kMax> played{};
  int count = 0;
};

struct RecordedEvent {
  double t;
  std::string kind, detail;
};
class RecordingEvents final : public EventSink {
 public:
  void event(double t, std::string_view kind, std::string_view detail) override {
    events.push_back({t, std::string(kind), std::string(detail)});
  }
  int count(const std::string& kind) const {
    int n = 0;
    for (const auto& e : events) n += e.kind == kind ? 1 : 0;
    return n;
  }
  const RecordedEvent* first(const std::string& kind) const {
    for (const auto& e : events)
      if (e.kind == kind) return &e;
    return nullptr;
  }
  std::vector<RecordedEvent> events;
};

class CountingTelemetry final : public TelemetrySink {
 public:
  void cycle(double, const CycleTimes& t, bool scan, bool updated, int) override {
    ++cycles;
    scans += scan ? 1 : 0;
    updates += updated ? 1 : 0;
    max_total_ms = std::max(max_total_ms, t.total_ms);
  }
  int cycles = 0, scans = 0, updates = 0;
  double max_total_ms = 0;
};

inline mcl::MclConfig test_mcl_config() {
  mcl::MclConfig c;
  c.particles.count = 500;
  c.sensor.max_range_m = kMaxRange;
  c.seed = 3;
  return c;
}

// Everything one test run needs, wired as `floorcast run` wires it.
struct Rig {
  io::testing::FakeClock clock;
  FakeWorld world;
  CountingCues cues;
  RecordingEvents events;
  CountingTelemetry telemetry;
  StatusBoard board;
  ModuleTables tables;
  Mission mission;

  template <class AnySite>
  Rig(AnySite& s, core::Pose2 truth_building, MissionConfig config = {},
      mcl::MclConfig mcl = test_mcl_config(), std::filesystem::path state_file = {},
      logs::LogWriter* record = nullptr, bool keep_events = true)
      : world(s.world, clock, truth_building),
        tables(ModuleTables::floors_layout(s.floors()), mcl),
        mission(MissionParts{clock, world, world, world, cues, board, &telemetry, nullptr,
                             keep_events ? &events : nullptr, record, std::move(state_file)},
                s.building, *s.graph, tables, config) {}

  // Cycles until `done` or `max_s` of robot time; returns whether done.
  template <class Done>
  bool run_until(Done&& done, double max_s) {
    const core::TimePoint end = clock.now() + core::Duration(std::int64_t(max_s * 1e9));
    while (clock.now() < end) {
      mission.step();
      if (done()) return true;
      clock.advance(std::chrono::milliseconds(100));
    }
    return false;
  }
  // The mission's estimate in the building frame.
  core::Pose2 estimate_building() const {
    return Site::to_building(mission.module(), mission.pose());
  }
  double error_m() const {
    const core::Pose2 e = estimate_building();
    return std::hypot(e.x - world.truth().x, e.y - world.truth().y);
  }
};

}  // namespace floorcast::robot::testing
