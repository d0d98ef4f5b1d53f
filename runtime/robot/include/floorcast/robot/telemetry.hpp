#pragma once
// TelemetrySink::cycle(), the seam the run loop reports each cycle's stage times through (the
// appendix's Figures 27-31): the CSV writer of telemetry_csv.hpp on the robot, fakes in tests.
#include "floorcast/robot/status.hpp"

namespace floorcast::robot {

class TelemetrySink {
 public:
  virtual ~TelemetrySink() = default;
  // One cycle: t_s on the robot's clock; scan: a new scan came; updated: the filter took it;
  // module: the current module. Never blocks for long (buffered writes).
  virtual void cycle(double t_s, const CycleTimes& times, bool scan, bool updated, int module) = 0;
};

}  // namespace floorcast::robot
