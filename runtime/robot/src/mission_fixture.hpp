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

// The robot's world on a FakeClock: base (odometry exact), drive sink, LIDAR.
class FakeWorld final : public io::BaseSource, public io::DriveSink, public io::ScanSource {
 public:
  FakeWorld(const SyntheticGrid& world, io::testing::FakeClock& clock, core::Pose2 truth)
      : clock_(clock),
        caster_(mcl::testing::exact_caster(world, kMaxRange)),
        truth_(truth),
        pending_(360) {
    next_scan_ = clock_.now() + scan_period;
    last_ = clock_.now();
  }

  core::Duration scan_period = std::chrono::milliseconds(200);
  double range_sd_m = 0.01;
  // Scans are not produced in [silent_from, silent_to).
  core::TimePoint silent_from{core::Duration::max()}, silent_to{core::Duration::max()};
  bool base_valid = true;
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
    command_ = c;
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
  }
  void cast(core::TimePoint at) {
    pending_.clear();
    constexpr int n = 360;
    const double inc = 2 * std::numbers::pi / n;
    for (int i = 0; i < n; ++i) {
      double r = caster_.range_m(truth_.position(), truth_.theta + i * inc);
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
  casters::GridDdaCaster caster_;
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
  Site& site;
  io::testing::FakeClock clock;
  FakeWorld world;
  CountingCues cues;
  RecordingEvents events;
  CountingTelemetry telemetry;
  StatusBoard board;
  ModuleTables tables;
  Mission mission;

  Rig(Site& s, core::Pose2 truth_building, MissionConfig config = {},
      mcl::MclConfig mcl = test_mcl_config(), std::filesystem::path state_file = {},
      logs::LogWriter* record = nullptr, bool keep_events = true)
      : site(s),
        world(s.world, clock, truth_building),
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
