#pragma once
// The world simulator's moving parts over a BuildingMap (docs/simulator.md): the robot's true
// pose and module, its differential-drive physics, its bumper, the doors and lift cars it passes
// through, people walking, and the ranges the LIDAR sees. No I/O and no threads of its own:
// the runner (simulator.hpp) steps it from the wheel speeds the OI was commanded and hands the
// wheel travel back to the OI's encoders. Thread-safe: every public call takes one mutex, so
// the LIDAR's thread reads ranges while the physics thread steps.
//
// Physics, per step of `step` (5 ms):
// - the encoders count what the wheels turn: the commanded speed times the step, plus encoder
//   noise (Gaussian, variance proportional to the distance: encoder_noise_m per sqrt(metre));
// - the ground moves each wheel by its turn times that wheel's slip scale, drawn once per run
//   from N(1, slip_sigma), so the encoders (what the runtime sees) differ from the motion;
// - the robot follows the exact unicycle arc of the two ground travels (Thrun et al. 2005,
//   p. 127, eq. 5.9: the circle of radius v / omega);
// - its disc (robot_radius_m) cannot enter a wall, a car wall or a person: the step is cut at
//   contact (bisection on the arc to 0.1 mm), the heading still turns, and the bumper is pressed
//   (left / right / both by the bearing of the contact point; nothing for a contact behind the
//   axle, the Roomba has no rear bumper). At 0.5 m/s a step moves 2.5 mm, far less than the
//   5 cm of the thinnest wall, so nothing tunnels.
#include <cstdint>
#include <mutex>
#include <optional>
#include <random>
#include <string>
#include <vector>

#include "floorcast/core/pose.hpp"
#include "floorcast/core/time.hpp"
#include "floorcast/roomba/odometry.hpp"
#include "floorcast/sim_world/building_map.hpp"

namespace floorcast::sim_world {

struct ModulePose {
  int module = -1;
  core::Pose2 pose;
};

struct WorldOptions {
  double slip_sigma = 0.01;        // per-wheel ground/encoder scale ~ N(1, sigma), drawn once
  double encoder_noise_m = 0.001;  // encoder noise sigma per sqrt(metre) travelled
  roomba::WheelGeometry wheels;    // wheel base for the arcs
  core::Duration step = std::chrono::milliseconds(5);
  core::Duration bump_hold = std::chrono::milliseconds(30);  // a pressed bumper's travel
  int people_per_module = 0;
  double person_radius_m = 0.25;
  double person_speed_mps = 0.5;
  double lift_wait_s = 0.0;  // the car comes this long after the robot stopped at its door
  double lift_ride_s_per_floor = 15.0;
  core::Duration lift_leave_after = core::seconds(1.0);  // inside and stopped this long
  core::Pose2 lidar_mount;  // the LIDAR in the robot frame (docs/frames.md; roomba.yaml: 0)
  std::uint64_t seed = 1;
  void validate() const;
};

struct WorldEvent {
  core::TimePoint t;
  std::string kind;  // bump, person_contact, door, lift_arrived, lift_departed, kidnap
  std::string detail;
};

struct Person {
  core::Vec2 position;
  std::vector<core::Vec2> path;  // still to walk, next first
  double waited_s = 0;
};

class World {
 public:
  // Throws floorcast::core::Error when the start is in an unknown module or its disc overlaps
  // a wall.
  World(const BuildingMap& map, WorldOptions options, ModulePose start);

  // One physics step ending at t, with the wheel speeds the OI was commanded (m/s).
  void step(core::TimePoint t, double left_mps, double right_mps);
  // Moves the robot elsewhere at once (refused into a wall).
  void kidnap(core::TimePoint t, ModulePose to);

  ModulePose robot() const;
  // What the encoders count: each wheel's travel since the start (m).
  std::pair<double, double> encoder_travel_m() const;
  // The bumper as the OI reports it (packet 7).
  std::pair<bool, bool> bumps() const;
  std::vector<WorldEvent> take_events();
  std::vector<Person> people(int module) const;
  // The slip scales drawn for this run (left, right).
  std::pair<double, double> slip() const { return {slip_l_, slip_r_}; }
  const BuildingMap& map() const { return map_; }

  // The range the LIDAR sees from `origin` along `bearing`, both in the LIDAR frame (the
  // RPLIDAR simulator sits at the identity; the world places it at robot ⊕ mount): walls, car
  // walls and people, on through open doors; max_m when nothing is nearer.
  double lidar_range(core::Vec2 origin, double bearing, double max_m) const;

  // The distance from p to the nearest obstacle (walls, car walls, people) of module m within
  // reach; tests and the start check use it.
  double clearance(int module, core::Vec2 p, double reach) const;

 private:
  struct LiftState {
    std::optional<core::TimePoint> called_at;  // the robot first stopped within 0.5 m
    bool away = false;                         // the car is on another floor
  };
  struct Ride {
    int module, car;
    std::size_t destination;
    core::TimePoint arrives;
  };
  double clearance_locked(int module, core::Vec2 p, double reach, core::Vec2* contact,
                          bool* wall) const;
  double cast_locked(int module, core::Vec2 p, core::Vec2 d, double max_m, int hops) const;
  bool car_door_closed(int module, int car, core::TimePoint t) const;
  core::Pose2 arc(const core::Pose2& p, double gl, double gr) const;
  void cross_doors(core::TimePoint t, core::Vec2 from);
  void update_lifts(core::TimePoint t, bool stopped);
  void step_people(double dt);
  void new_path(int module, Person& p);
  core::Vec2 random_free_point(int module);
  void emit(core::TimePoint t, std::string kind, std::string detail);
  std::size_t index(int module) const;

  const BuildingMap& map_;
  WorldOptions o_;
  mutable std::mutex mutex_;
  std::mt19937_64 rng_;
  double slip_l_ = 1, slip_r_ = 1;
  ModulePose robot_;
  double enc_l_ = 0, enc_r_ = 0;
  core::TimePoint now_{};
  core::TimePoint bump_until_{};
  bool bump_left_ = false, bump_right_ = false;
  std::optional<core::TimePoint> last_blocked_;  // the last step a contact cut
  std::vector<std::vector<Person>> people_;      // per module (index as in map_.modules())
  std::vector<std::vector<LiftState>> lifts_;    // per module, per car
  std::optional<core::TimePoint> stopped_inside_since_;
  bool car_armed_ = true;  // after a ride the robot must leave the car before it leaves again
  std::optional<Ride> ride_;
  std::optional<int> came_from_;  // the module of the last ride's start
  std::vector<WorldEvent> events_;
};

// The world seen from the LIDAR, as the RPLIDAR simulator asks for it: origin and heading in
// the LIDAR's own frame (the simulator's pose stays at the identity), so the module and the
// pose a node is cast from are read together, under the world's lock.
class LidarView final : public core::RangeSource {
 public:
  LidarView(const World& world, double max_range_m) : world_(world), max_(max_range_m) {}
  double range_m(core::Vec2 origin, double theta_rad) const override {
    return world_.lidar_range(origin, theta_rad, max_);
  }

 private:
  const World& world_;
  double max_;
};

}  // namespace floorcast::sim_world
