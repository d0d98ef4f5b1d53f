#pragma once
// Shared by the filter's tests and benchmarks: a 10 m x 8 m room at 10 cm with a few boxes
// (no symmetry), its exact ray table, and a rectangular drive through it.
#include <memory>
#include <vector>

#include "floorcast/mcl/particle_filter.hpp"
#include "floorcast/mcl_testing/test_table.hpp"

namespace floorcast::mcl::testing {

inline SyntheticGrid room_grid(double res = 0.1) {
  const int rows = int(std::lround(8.0 / res)), cols = int(std::lround(10.0 / res));
  SyntheticGrid g(rows, cols, res, {-1.0, -2.0});  // an origin off zero, to catch frame slips
  g.border();
  auto box = [&](double x0, double y0, double x1, double y1) {  // in metres from the corner
    g.box(int(y0 / res), int(x0 / res), int(y1 / res) - 1, int(x1 / res) - 1);
  };
  box(4.0, 3.5, 5.5, 4.5);
  box(6.5, 4.5, 7.0, 5.5);
  box(0.1, 7.0, 1.0, 7.9);
  box(9.0, 0.1, 9.9, 1.2);
  return g;
}

// Robot poses along a rectangle (2,2) -> (8,2) -> (8,6) -> (2,6) -> (2,2) in the room's
// corner frame, shifted by the grid origin; steps of 0.2 m, turns in place of 0.3 rad.
inline std::vector<core::Pose2> room_drive(core::Vec2 origin = {-1.0, -2.0}, int laps = 1) {
  std::vector<core::Pose2> out;
  const core::Vec2 corners[] = {{2, 2}, {8, 2}, {8, 6}, {2, 6}};
  core::Pose2 p{origin.x + 2, origin.y + 2, 0};
  out.push_back(p);
  for (int lap = 0; lap < laps; ++lap)
    for (int side = 0; side < 4; ++side) {
      const core::Vec2 to = origin + corners[(side + 1) % 4];
      const double heading = std::atan2(to.y - p.y, to.x - p.x);
      while (std::abs(core::angle_diff(heading, p.theta)) > 1e-9) {
        const double d = core::angle_diff(heading, p.theta);
        p.theta = core::wrap_angle(p.theta + std::clamp(d, -0.3, 0.3));
        out.push_back(p);
      }
      while (std::hypot(to.x - p.x, to.y - p.y) > 1e-9) {
        const double d = std::min(0.2, std::hypot(to.x - p.x, to.y - p.y));
        p.x += d * std::cos(p.theta);
        p.y += d * std::sin(p.theta);
        out.push_back(p);
      }
    }
  return out;
}

struct RoomWorld {
  SyntheticGrid grid = room_grid();
  InMemoryTable table{grid, 360, 12.0};
};

inline const RoomWorld& room_world() {
  static const RoomWorld* w = new RoomWorld();
  return *w;
}

}  // namespace floorcast::mcl::testing
