#pragma once
// The one seam every range computation sits behind (STYLE.md §4): the slow reference caster
// (the test oracle), the Embree caster (the table builder) and the mapped ray table (the
// runtime) all answer the same question.
#include <cstddef>

#include "floorcast/core/geometry.hpp"

namespace floorcast::core {

class RangeSource {
 public:
  virtual ~RangeSource() = default;
  // Distance in metres from `origin` (map frame) along heading `theta_rad` (counter-clockwise
  // from +x) to the nearest obstacle, capped at the source's maximum range; 0 when the origin
  // lies inside an obstacle.
  virtual double range_m(Vec2 origin, double theta_rad) const = 0;
};

}  // namespace floorcast::core
