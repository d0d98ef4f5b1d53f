#include "floorcast/sim_world/world.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>

#include "floorcast/core/error.hpp"

namespace floorcast::sim_world {

namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();
constexpr double kDeg = std::numbers::pi / 180.0;
// A contact within 15 degrees of straight ahead presses both halves of the Roomba's bumper.
constexpr double kBothBumpersRad = 15.0 * kDeg;
constexpr double kNewBumpAfterS = 0.5;    // a contact this long after the last is a new bump
constexpr double kPersonGiveUpS = 3.0;    // a person blocked by the robot this long turns away
constexpr double kPeopleKeepAwayM = 1.5;  // from the robot's start
constexpr double kCallDistanceM = 0.5;    // stopping this close to a lift door calls the car

double ray_disc(core::Vec2 p, core::Vec2 d, core::Vec2 c, double radius) {
  const core::Vec2 w = p - c;
  const double b = dot(w, d), cc = dot(w, w) - radius * radius;
  const double disc = b * b - cc;
  if (disc < 0) return kInf;
  const double t = -b - std::sqrt(disc);
  if (t >= 0) return t;
  return cc <= 0 ? 0.0 : kInf;  // inside: 0
}

double segment_distance(core::Vec2 p, const casters::Segment& s, core::Vec2* nearest) {
  const core::Vec2 e = s.b - s.a;
  const double ee = dot(e, e);
  const double t = ee > 0 ? std::clamp(dot(p - s.a, e) / ee, 0.0, 1.0) : 0.0;
  const core::Vec2 q = s.a + t * e;
  if (nearest) *nearest = q;
  return core::norm(p - q);
}

std::string fmt(double v) {
  char b[32];
  std::snprintf(b, sizeof b, "%.4f", v);
  return b;
}

}  // namespace

void WorldOptions::validate() const {
  if (!(slip_sigma >= 0 && slip_sigma < 0.2))
    core::fail("world: slip sigma ", slip_sigma, " (expected 0 <= sigma < 0.2)");
  if (!(encoder_noise_m >= 0 && encoder_noise_m < 0.1))
    core::fail("world: encoder noise ", encoder_noise_m, " m/sqrt(m) (expected 0 .. 0.1)");
  wheels.validate();
  if (step <= core::Duration::zero() || step > std::chrono::milliseconds(50))
    core::fail("world: physics step ", core::to_seconds(step), " s (expected (0, 0.05])");
  if (people_per_module < 0 || people_per_module > 100)
    core::fail("world: ", people_per_module, " people per module (expected 0..100)");
  if (!(person_radius_m > 0 && person_speed_mps >= 0))
    core::fail("world: person radius ", person_radius_m, " m, speed ", person_speed_mps, " m/s");
  if (!(lift_wait_s >= 0 && std::isfinite(lift_wait_s)))
    core::fail("--lift-wait ", lift_wait_s, " s (expected >= 0)");
  if (!(lift_ride_s_per_floor >= 0 && std::isfinite(lift_ride_s_per_floor)))
    core::fail("--lift-ride ", lift_ride_s_per_floor, " s (expected >= 0)");
}

World::World(const BuildingMap& map, WorldOptions options, ModulePose start)
    : map_(map), o_(options), rng_(options.seed) {
  o_.validate();
  (void)index(start.module);  // throws naming the known modules
  if (o_.slip_sigma > 0) {
    std::normal_distribution<double> slip(1.0, o_.slip_sigma);
    slip_l_ = slip(rng_);
    slip_r_ = slip(rng_);
  }
  lifts_.resize(map_.modules().size());
  people_.resize(map_.modules().size());
  for (std::size_t i = 0; i < map_.modules().size(); ++i)
    lifts_[i].resize(map_.modules()[i].cars().size());
  const double r = map_.robot_radius_m();
  const double c = clearance(start.module, start.pose.position(), r + 0.05);
  if (c < r)
    core::fail("start ", start.module, ":", start.pose.x, ",", start.pose.y,
               " is in a wall: the robot's disc (radius ", r, " m) reaches an obstacle ", c,
               " m from its centre");
  robot_ = start;
  robot_.pose.theta = core::wrap_angle(robot_.pose.theta);
  for (std::size_t i = 0; i < map_.modules().size(); ++i) {
    const ModuleMap& m = map_.modules()[i];
    if (!m.planner() || m.planner()->mesh().triangles.empty()) continue;
    for (int k = 0; k < o_.people_per_module; ++k) {
      Person p;
      for (int attempt = 0; attempt < 100; ++attempt) {
        p.position = random_free_point(m.id());
        if (m.id() != start.module ||
            core::norm(p.position - start.pose.position()) > kPeopleKeepAwayM)
          break;
      }
      new_path(m.id(), p);
      people_[i].push_back(std::move(p));
    }
  }
}

std::size_t World::index(int module) const {
  const auto& ms = map_.modules();
  for (std::size_t i = 0; i < ms.size(); ++i)
    if (ms[i].id() == module) return i;
  (void)map_.module(module);  // throws
  return 0;
}

core::Vec2 World::random_free_point(int module) {
  const auto& mesh = map_.module(module).planner()->mesh();
  double total = 0;
  std::vector<double> cumulative(mesh.triangles.size());
  for (std::size_t t = 0; t < mesh.triangles.size(); ++t) {
    const auto& tri = mesh.triangles[t];
    const core::Vec2 a = mesh.vertices[std::size_t(tri[0])], b = mesh.vertices[std::size_t(tri[1])],
                     c = mesh.vertices[std::size_t(tri[2])];
    total += 0.5 * std::abs(cross(b - a, c - a));
    cumulative[t] = total;
  }
  std::uniform_real_distribution<double> u01(0.0, 1.0);
  const double pick = u01(rng_) * total;
  const std::size_t t = std::size_t(std::min<std::ptrdiff_t>(
      std::lower_bound(cumulative.begin(), cumulative.end(), pick) - cumulative.begin(),
      std::ptrdiff_t(cumulative.size()) - 1));
  const auto& tri = mesh.triangles[t];
  const core::Vec2 a = mesh.vertices[std::size_t(tri[0])], b = mesh.vertices[std::size_t(tri[1])],
                   c = mesh.vertices[std::size_t(tri[2])];
  double s = u01(rng_), q = u01(rng_);
  if (s + q > 1) {
    s = 1 - s;
    q = 1 - q;
  }
  return a + s * (b - a) + q * (c - a);
}

void World::new_path(int module, Person& p) {
  const nav::MeshPlanner& planner = *map_.module(module).planner();
  p.path.clear();
  p.waited_s = 0;
  const core::Vec2 target = random_free_point(module);
  const auto path = planner.path(planner.locate(p.position), planner.locate(target));
  if (path && path->points.size() >= 2) p.path.assign(path->points.begin() + 1, path->points.end());
}

void World::step_people(double dt) {
  const double keep = o_.person_radius_m + map_.robot_radius_m() + 0.01;
  for (std::size_t i = 0; i < people_.size(); ++i) {
    const int module = map_.modules()[i].id();
    for (Person& p : people_[i]) {
      if (p.path.empty()) {
        new_path(module, p);
        continue;
      }
      double left = o_.person_speed_mps * dt;
      core::Vec2 pos = p.position;
      std::size_t next = 0;
      while (left > 0 && next < p.path.size()) {
        const core::Vec2 e = p.path[next] - pos;
        const double len = core::norm(e);
        if (len <= left) {
          pos = p.path[next++];
          left -= len;
        } else {
          pos = pos + (left / len) * e;
          left = 0;
        }
      }
      // People do not walk into the robot: they wait, then turn away.
      if (module == robot_.module && core::norm(pos - robot_.pose.position()) < keep &&
          core::norm(pos - robot_.pose.position()) <
              core::norm(p.position - robot_.pose.position())) {
        p.waited_s += dt;
        if (p.waited_s > kPersonGiveUpS) new_path(module, p);
        continue;
      }
      p.position = pos;
      p.waited_s = 0;
      p.path.erase(p.path.begin(), p.path.begin() + std::ptrdiff_t(next));
    }
  }
}

bool World::car_door_closed(int module, int car, core::TimePoint t) const {
  if (ride_ && ride_->module == module && ride_->car == car) return true;  // riding: shut
  if (o_.lift_wait_s <= 0) return false;  // the car waits open on every floor
  const auto& st = lifts_[index(module)][std::size_t(car)];
  return !(st.called_at && t >= *st.called_at + core::seconds(o_.lift_wait_s));
}

double World::clearance_locked(int module, core::Vec2 p, double reach, core::Vec2* contact,
                               bool* wall) const {
  core::Vec2 q{};
  double best = map_.wall_distance(module, p, reach, &q);
  bool is_wall = true;
  const ModuleMap& m = map_.module(module);
  for (std::size_t c = 0; c < m.cars().size(); ++c) {
    const LiftCar& car = m.cars()[c];
    core::Vec2 n{};
    for (const auto& w : car.walls()) {
      const double d = segment_distance(p, w, &n);
      if (d < best) best = d, q = n, is_wall = true;
    }
    if (car_door_closed(module, int(c), now_)) {
      const double d = segment_distance(p, car.door_line(), &n);
      if (d < best) best = d, q = n, is_wall = true;
    }
  }
  for (const Person& person : people_[index(module)]) {
    const double d = core::norm(p - person.position) - o_.person_radius_m;
    if (d < best) {
      best = std::max(0.0, d);
      const double len = core::norm(person.position - p);
      q = len > 0 ? p + (std::max(0.0, d) / len) * (person.position - p) : p;
      is_wall = false;
    }
  }
  if (contact) *contact = q;
  if (wall) *wall = is_wall;
  return best;
}

double World::clearance(int module, core::Vec2 p, double reach) const {
  std::lock_guard lock(mutex_);
  (void)index(module);
  return clearance_locked(module, p, reach, nullptr, nullptr);
}

double World::cast_locked(int module, core::Vec2 p, core::Vec2 d, double max_m, int hops) const {
  const BuildingMap::Hit hit = map_.cast(module, p, d, max_m);
  double extra = kInf;
  const ModuleMap& m = map_.module(module);
  for (std::size_t c = 0; c < m.cars().size(); ++c) {
    const LiftCar& car = m.cars()[c];
    for (const auto& w : car.walls()) extra = std::min(extra, casters::ray_segment(p, d, w));
    if (car_door_closed(module, int(c), now_))
      extra = std::min(extra, casters::ray_segment(p, d, car.door_line()));
  }
  for (const Person& person : people_[index(module)])
    extra = std::min(extra, ray_disc(p, d, person.position, o_.person_radius_m));
  if (extra < hit.range_m) return extra;
  if (hit.left_grid && hops > 0 && hit.range_m < max_m) {
    constexpr double kNudge = 1e-6;
    const auto there = map_.through_door(module, p + (hit.range_m + kNudge) * d);
    if (there)
      return hit.range_m + kNudge +
             cast_locked(there->first, there->second, d, max_m - hit.range_m - kNudge, hops - 1);
  }
  return hit.range_m;
}

double World::lidar_range(core::Vec2 origin, double bearing, double max_m) const {
  std::lock_guard lock(mutex_);
  const core::Pose2 lidar = robot_.pose.compose(o_.lidar_mount);
  const core::Vec2 p = lidar.transform(origin);
  const double heading = lidar.theta + bearing;
  return std::min(max_m,
                  cast_locked(robot_.module, p, {std::cos(heading), std::sin(heading)}, max_m, 2));
}

core::Pose2 World::arc(const core::Pose2& p, double gl, double gr) const {
  const double ds = 0.5 * (gl + gr), dth = (gr - gl) / o_.wheels.wheel_base_m;
  core::Pose2 q = p;
  if (std::abs(dth) < 1e-12) {
    q.x += ds * std::cos(p.theta);
    q.y += ds * std::sin(p.theta);
  } else {
    const double radius = ds / dth;
    q.x += radius * (std::sin(p.theta + dth) - std::sin(p.theta));
    q.y -= radius * (std::cos(p.theta + dth) - std::cos(p.theta));
  }
  q.theta = core::wrap_angle(p.theta + dth);
  return q;
}

void World::emit(core::TimePoint t, std::string kind, std::string detail) {
  events_.push_back({t, std::move(kind), std::move(detail)});
}

void World::step(core::TimePoint t, double left_mps, double right_mps) {
  std::lock_guard lock(mutex_);
  const double dt = core::to_seconds(o_.step);
  now_ = t;
  // The encoders count the wheels' turn; the ground takes it times the slip.
  const double tl = left_mps * dt, tr = right_mps * dt;
  if (o_.encoder_noise_m > 0) {
    std::normal_distribution<double> n01(0.0, 1.0);
    enc_l_ += tl + o_.encoder_noise_m * std::sqrt(std::abs(tl)) * n01(rng_);
    enc_r_ += tr + o_.encoder_noise_m * std::sqrt(std::abs(tr)) * n01(rng_);
  } else {
    enc_l_ += tl;
    enc_r_ += tr;
  }
  const double gl = tl * slip_l_, gr = tr * slip_r_;
  const double radius = map_.robot_radius_m(), reach = radius + 0.05;
  const core::Pose2 from = robot_.pose;
  const core::Pose2 to = arc(from, gl, gr);
  const double c0 = clearance_locked(robot_.module, from.position(), reach, nullptr, nullptr);
  const double c1 = clearance_locked(robot_.module, to.position(), reach, nullptr, nullptr);
  if (c1 >= radius || (c0 < radius && c1 >= c0)) {
    robot_.pose = to;
  } else {
    double lo = 0, hi = 1;  // lo: free, hi: in contact
    while ((hi - lo) * std::hypot(gl, gr) > 1e-4) {
      const double mid = 0.5 * (lo + hi);
      const core::Pose2 q = arc(from, mid * gl, mid * gr);
      if (clearance_locked(robot_.module, q.position(), reach, nullptr, nullptr) >= radius)
        lo = mid;
      else
        hi = mid;
    }
    robot_.pose = arc(from, lo * gl, lo * gr);
    robot_.pose.theta = to.theta;  // a disc turns freely against a wall
    core::Vec2 contact{};
    bool wall = true;
    const core::Pose2 touching = arc(from, hi * gl, hi * gr);
    clearance_locked(robot_.module, touching.position(), reach, &contact, &wall);
    const core::Vec2 rel = contact - touching.position();
    const double bearing = core::angle_diff(std::atan2(rel.y, rel.x), touching.theta);
    if (std::abs(bearing) <= std::numbers::pi / 2) {
      const bool both = std::abs(bearing) <= kBothBumpersRad;
      bump_left_ = both || bearing > 0;
      bump_right_ = both || bearing < 0;
      bump_until_ = t + o_.bump_hold;
    }
    if (!last_blocked_ || t - *last_blocked_ > core::seconds(kNewBumpAfterS))
      emit(t, wall ? "bump" : "person_contact",
           std::to_string(robot_.module) + " " + fmt(robot_.pose.x) + " " + fmt(robot_.pose.y));
    last_blocked_ = t;
  }
  if (t >= bump_until_) bump_left_ = bump_right_ = false;
  cross_doors(t, from.position());
  update_lifts(t, left_mps == 0 && right_mps == 0);
  step_people(dt);
}

void World::cross_doors(core::TimePoint t, core::Vec2 from) {
  const core::Vec2 to = robot_.pose.position();
  if (from == to) return;
  for (const Door& d : map_.module(robot_.module).doors()) {
    const core::Vec2 e = d.b - d.a;
    const double s0 = cross(e, from - d.a), s1 = cross(e, to - d.a);
    if ((s0 < 0) == (s1 < 0)) continue;
    const double f = s0 / (s0 - s1);
    const core::Vec2 x = from + f * (to - from);
    const double along = dot(x - d.a, e) / dot(e, e);
    if (along < 0 || along > 1) continue;
    robot_.module = d.to_module;
    robot_.pose.x += d.shift.x;
    robot_.pose.y += d.shift.y;
    emit(t, "door", std::to_string(d.to_module));
    return;
  }
}

void World::update_lifts(core::TimePoint t, bool stopped) {
  if (ride_) {
    if (t < ride_->arrives) return;
    const ModuleMap& from = map_.module(ride_->module);
    const LiftCar::Destination& d =
        from.cars()[std::size_t(ride_->car)].destinations[ride_->destination];
    const core::Vec2 p = d.to_other.transform(robot_.pose.position());
    robot_.pose = {p.x, p.y, core::wrap_angle(robot_.pose.theta + d.to_other.theta)};
    came_from_ = ride_->module;
    robot_.module = d.module;
    lifts_[index(ride_->module)][std::size_t(ride_->car)].called_at.reset();  // gone with us
    lifts_[index(d.module)][std::size_t(d.car)].called_at = t - core::seconds(o_.lift_wait_s);
    ride_.reset();
    car_armed_ = false;
    stopped_inside_since_.reset();
    emit(t, "lift_arrived", std::to_string(d.module));
    return;
  }
  const ModuleMap& m = map_.module(robot_.module);
  const core::Vec2 p = robot_.pose.position();
  auto& states = lifts_[index(robot_.module)];
  for (std::size_t c = 0; c < m.cars().size(); ++c) {
    const LiftCar& car = m.cars()[c];
    // --lift-wait: stopping at the door calls the car.
    if (stopped && !states[c].called_at &&
        segment_distance(p, {car.a, car.b}, nullptr) <= kCallDistanceM)
      states[c].called_at = t;
    if (!car.inside(p)) continue;
    if (!car_armed_ || !stopped) {
      stopped_inside_since_.reset();
      return;
    }
    if (!stopped_inside_since_) stopped_inside_since_ = t;
    if (t - *stopped_inside_since_ < o_.lift_leave_after) return;
    // Where to: with several (a car in the middle of a shaft), not back where the robot came
    // from, and up rather than down. The contract leaves the choice to the world; the robot
    // has no way to press a button.
    std::size_t pick = 0;
    int best = std::numeric_limits<int>::min();
    for (std::size_t i = 0; i < car.destinations.size(); ++i) {
      const auto& d = car.destinations[i];
      const int score = (came_from_ && *came_from_ == d.module ? -1000 : 0) +
                        (map_.module(d.module).floor() > m.floor() ? 1 : 0);
      if (score > best) best = score, pick = i;
    }
    const auto& d = car.destinations[pick];
    ride_ =
        Ride{robot_.module, int(c), pick, t + core::seconds(o_.lift_ride_s_per_floor * d.floors)};
    stopped_inside_since_.reset();
    emit(t, "lift_departed", std::to_string(d.module));
    return;
  }
  car_armed_ = true;  // outside every car
  stopped_inside_since_.reset();
}

void World::kidnap(core::TimePoint t, ModulePose to) {
  std::lock_guard lock(mutex_);
  (void)index(to.module);
  const double r = map_.robot_radius_m();
  const double c = clearance_locked(to.module, to.pose.position(), r + 0.05, nullptr, nullptr);
  if (c < r)
    core::fail("kidnap to ", to.module, ":", to.pose.x, ",", to.pose.y,
               " is in a wall: the robot's disc reaches an obstacle ", c, " m from its centre");
  robot_ = to;
  robot_.pose.theta = core::wrap_angle(to.pose.theta);
  ride_.reset();
  stopped_inside_since_.reset();
  emit(t, "kidnap",
       std::to_string(to.module) + " " + fmt(to.pose.x) + " " + fmt(to.pose.y) + " " +
           fmt(robot_.pose.theta));
}

ModulePose World::robot() const {
  std::lock_guard lock(mutex_);
  return robot_;
}

std::pair<double, double> World::encoder_travel_m() const {
  std::lock_guard lock(mutex_);
  return {enc_l_, enc_r_};
}

std::pair<bool, bool> World::bumps() const {
  std::lock_guard lock(mutex_);
  return {bump_left_, bump_right_};
}

std::vector<WorldEvent> World::take_events() {
  std::lock_guard lock(mutex_);
  std::vector<WorldEvent> out;
  out.swap(events_);
  return out;
}

std::vector<Person> World::people(int module) const {
  std::lock_guard lock(mutex_);
  return people_[index(module)];
}

}  // namespace floorcast::sim_world
