#include "fake_robot.hpp"

#include <cmath>
#include <numbers>
#include <optional>
#include <vector>

#include "fixture.hpp"

namespace floorcast::console::testing {

namespace {

constexpr double kSpeed = 0.4;  // m/s
constexpr double kDt = 0.1;     // s per published status

const char* kind_name(robot::Request::Kind k) {
  switch (k) {
    case robot::Request::Kind::set_start:
      return "set_start";
    case robot::Request::Kind::global:
      return "global";
    case robot::Request::Kind::set_goal:
      return "set_goal";
    case robot::Request::Kind::stop:
      return "stop";
    case robot::Request::Kind::resume:
      return "resume";
  }
  return "?";
}

constexpr double kMaxRange = 8.0;  // m, beyond it a beam has no return

// March along the beam in quarter cells until an occupied cell; no return past kMaxRange.
std::optional<core::Vec2> cast(const artifacts::OccupancyGrid& g, core::Vec2 from, double angle) {
  const double step = g.geometry().resolution_m() / 4;
  const core::Vec2 d{std::cos(angle), std::sin(angle)};
  for (double r = 0; r < kMaxRange; r += step) {
    const core::Vec2 p = from + r * d;
    if (g.occupied_or_outside(g.geometry().cell_of(p))) return p;
  }
  return std::nullopt;
}

// Whether a disc of the robot's radius (0.17 m) moves from a to b without touching a wall.
bool clear(const artifacts::OccupancyGrid& g, core::Vec2 a, core::Vec2 b) {
  const double len = core::norm(b - a), res = g.geometry().resolution_m();
  for (double t = 0; t <= len; t += res) {
    const core::Vec2 p = len > 0 ? a + (t / len) * (b - a) : a;
    for (double dx = -0.17; dx <= 0.17; dx += res)
      for (double dy = -0.17; dy <= 0.17; dy += res)
        if (g.occupied_or_outside(g.geometry().cell_of(p + core::Vec2{dx, dy}))) return false;
  }
  return true;
}

// Straight when it can, else an L around what is in the way (the fixture's pillar).
std::vector<core::Vec2> route(const artifacts::OccupancyGrid& g, core::Vec2 a, core::Vec2 b) {
  if (clear(g, a, b)) return {a, b};
  for (const core::Vec2 corner : {core::Vec2{b.x, a.y}, core::Vec2{a.x, b.y}})
    if (clear(g, a, corner) && clear(g, corner, b)) return {a, corner, b};
  return {a, b};
}

}  // namespace

FakeRobot::FakeRobot(robot::StatusBoard& board, std::ostream& log, core::Pose2 start)
    : board_(board), log_(log), grids_{fixture_grid(0), fixture_grid(1)} {
  s_.state = robot::RunState::ready;
  s_.message = "ready";
  s_.module = 0;
  s_.floor = 0;
  s_.localized = true;
  s_.pose = start;
  s_.battery = {2400.0, 2696.0, 15.2, -0.9, 0};
  thread_ = std::thread([this] { run(); });
}

FakeRobot::~FakeRobot() {
  {
    std::lock_guard lock(mutex_);
    stop_ = true;
  }
  wake_.notify_all();
  thread_.join();
}

void FakeRobot::run() {
  auto next = std::chrono::steady_clock::now();
  while (true) {
    robot::Request r;
    while (board_.take_request(r)) handle(r);
    step(kDt);
    publish();
    next += std::chrono::milliseconds(100);
    std::unique_lock lock(mutex_);
    if (wake_.wait_until(lock, next, [&] { return stop_; })) return;
  }
}

void FakeRobot::handle(const robot::Request& r) {
  log_ << "request " << kind_name(r.kind) << " module=" << r.module << " x=" << r.pose.x
       << " y=" << r.pose.y << " theta=" << r.pose.theta << std::endl;
  using Kind = robot::Request::Kind;
  switch (r.kind) {
    case Kind::set_start:
      s_.module = r.module;
      s_.floor = r.module;  // the fixture's module N is on floor N
      s_.pose = r.pose;
      s_.localized = true;
      s_.state = robot::RunState::ready;
      s_.message = "start pose set";
      s_.path.clear();
      s_.has_goal = false;
      break;
    case Kind::global:
      s_.module = r.module;
      s_.floor = r.module;
      s_.localized = false;
      s_.state = robot::RunState::localizing;
      s_.message = "global localization";
      localizing_left_s_ = 2.0;
      break;
    case Kind::set_goal:
      if (!s_.localized) {
        s_.message = "no pose yet: set the start first";
      } else if (r.module != s_.module) {
        s_.message = "the demo robot drives within its module only";
      } else {
        s_.has_goal = true;
        s_.goal_module = r.module;
        s_.goal = r.pose.position();
        s_.path = route(grids_[s_.module == 1 ? 1 : 0], s_.pose.position(), s_.goal);
        next_vertex_ = 1;
        driven_m_ = 0;
        route_m_ = 0;
        for (std::size_t i = 1; i < s_.path.size(); ++i)
          route_m_ += core::norm(s_.path[i] - s_.path[i - 1]);
        announced_ = 0;
        s_.progress = 0;
        s_.state = robot::RunState::driving;
        s_.message = "start";
      }
      break;
    case Kind::stop:
      if (s_.state == robot::RunState::driving) {
        s_.state = robot::RunState::stopped;
        s_.message = "stopped";
      }
      break;
    case Kind::resume:
      if (s_.state == robot::RunState::stopped) {
        s_.state = robot::RunState::driving;
        s_.message = "resumed";
      }
      break;
  }
}

void FakeRobot::step(double dt) {
  s_.t_s += dt;
  std::normal_distribution<double> noise(0.0, 1.0);
  if (s_.state == robot::RunState::localizing) {
    localizing_left_s_ -= dt;
    if (localizing_left_s_ <= 0) {
      s_.localized = true;
      s_.state = robot::RunState::ready;
      s_.message = "localized";
    }
  }
  if (s_.state == robot::RunState::driving && next_vertex_ < s_.path.size()) {
    const core::Vec2 target = s_.path[next_vertex_];
    const core::Vec2 d = target - s_.pose.position();
    const double left = core::norm(d), move = std::min(left, kSpeed * dt);
    if (left > 1e-9) {
      s_.pose.theta = std::atan2(d.y, d.x);
      s_.pose.x += move * d.x / left;
      s_.pose.y += move * d.y / left;
      driven_m_ += move;
    }
    if (left - move < 1e-9) ++next_vertex_;
    s_.progress = route_m_ > 0 ? std::min(1.0, driven_m_ / route_m_) : 1.0;
    const int quarter = int(s_.progress * 4 + 1e-9);
    if (quarter > announced_ && quarter < 4) {
      announced_ = quarter;
      s_.message = std::to_string(quarter * 25) + " percent";
    }
    if (next_vertex_ >= s_.path.size()) {
      s_.state = robot::RunState::arrived;
      s_.message = "arrived";
      s_.progress = 1.0;
    }
    s_.battery.charge_mah -= 0.05;
  }
  // A cloud and a covariance like a tracking filter's: 5 cm and 3 degrees; spread over the
  // room while localizing globally.
  const auto& g = grids_[s_.module == 1 ? 1 : 0].geometry();
  std::uniform_real_distribution<double> ux(g.origin_m().x, g.origin_m().x + g.width_m()),
      uy(g.origin_m().y, g.origin_m().y + g.height_m()), ut(-std::numbers::pi, std::numbers::pi);
  s_.particles.resize(s_.localized ? 300 : 1000);
  for (auto& p : s_.particles)
    p = s_.localized ? core::Pose2{s_.pose.x + 0.05 * noise(rng_), s_.pose.y + 0.03 * noise(rng_),
                                   s_.pose.theta + 0.05 * noise(rng_)}
                     : core::Pose2{ux(rng_), uy(rng_), ut(rng_)};
  s_.covariance.setZero();
  s_.covariance.diagonal() << 0.05 * 0.05, 0.03 * 0.03, 0.05 * 0.05;
  s_.lost = s_.localized ? 0.05 : 0.9;
  s_.scan.clear();
  for (int i = 0; i < 360; i += 2)
    if (const auto p = cast(grids_[s_.module == 1 ? 1 : 0], s_.pose.position(),
                            s_.pose.theta + std::numbers::pi * i / 180.0))
      s_.scan.push_back(*p);
  std::uniform_real_distribution<double> ms(0.2, 1.0);
  s_.cycle = {0.4 * ms(rng_), 0.1 * ms(rng_), 6.0 * ms(rng_) + 2.0, 1.5 * ms(rng_), 0};
  s_.cycle.total_ms = s_.cycle.sensors_ms + s_.cycle.lidar_ms + s_.cycle.localization_ms +
                      s_.cycle.navigation_ms + 0.3;
}

void FakeRobot::publish() { board_.publish(s_); }

}  // namespace floorcast::console::testing
