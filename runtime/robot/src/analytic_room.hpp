#pragma once
// The room [0, w] x [0, h] as a RangeSource with exact ray-box distances, for the tests of the
// scan checks: every expected range is known in closed form. 0 outside the room (inside a
// wall), capped at max_range.
#include <algorithm>
#include <cmath>
#include <limits>

#include "floorcast/core/range_source.hpp"

namespace floorcast::robot::analytic {

struct Room : core::RangeSource {
  double w = 6, h = 4, max_range = 12;
  Room() = default;
  Room(double width, double height) : w(width), h(height) {}
  double range_m(core::Vec2 o, double theta) const override {
    if (o.x <= 0 || o.x >= w || o.y <= 0 || o.y >= h) return 0.0;
    const double dx = std::cos(theta), dy = std::sin(theta);
    double t = std::numeric_limits<double>::infinity();
    if (dx > 1e-12) t = std::min(t, (w - o.x) / dx);
    if (dx < -1e-12) t = std::min(t, -o.x / dx);
    if (dy > 1e-12) t = std::min(t, (h - o.y) / dy);
    if (dy < -1e-12) t = std::min(t, -o.y / dy);
    return std::min(t, max_range);
  }
};

}  // namespace floorcast::robot::analytic
