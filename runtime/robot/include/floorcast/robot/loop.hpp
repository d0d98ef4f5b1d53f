#pragma once
// The robot's main loop (DESIGN.md "Seams"): one cycle per LIDAR revolution. It sees only the
// seams — io::Clock, io::ScanSource, io::BaseSource, Localizer, EstimateSink, io::DriveSink —
// so `floorcast replay` (log-backed sources, runtime/replay) runs the very loop the robot runs
// on its devices.
//
// A cycle: wait for the next scan (until clock.now() + scan_timeout); poll the base for the
// newest odometry; localize; publish the estimate; command the base. The scan comes first and
// the base second because the odometry that belongs to a scan is the newest one once the scan
// is complete (a revolution ends at the scan's stamp; polling never blocks).
//
// Navigation is not here yet (issues 11 and 12 add the Planner and Controller seams): until it
// is, every cycle commands io::DriveCommand::stop(), so a connected base holds still, and so
// does it when scans or odometry stop coming. The replay passes no DriveSink at all.
//
// step() allocates nothing once the scan storage reserved at construction suffices.
#include <chrono>
#include <cstddef>

#include "floorcast/core/time.hpp"
#include "floorcast/io/base.hpp"
#include "floorcast/io/clock.hpp"
#include "floorcast/io/scan.hpp"
#include "floorcast/robot/localizer.hpp"

namespace floorcast::robot {

// Where the loop's estimates go: the track writer today (runtime/replay), telemetry later.
class EstimateSink {
 public:
  virtual ~EstimateSink() = default;
  virtual void publish(const Estimate& estimate) = 0;
};

struct LoopConfig {
  // How long a cycle waits for a scan. The RPLIDAR A1 completes a revolution every ~180 ms
  // (5.5 Hz); half a second without one is a stalled device, not a slow one.
  core::Duration scan_timeout = std::chrono::milliseconds(500);
  // Beams reserved in the loop's scan up front (RPLIDAR A1: ~360 per revolution; CARMEN logs
  // 180..361), so that no cycle allocates.
  std::size_t max_beams = 2048;
};

struct LoopStats {
  std::size_t cycles = 0;
  std::size_t scans = 0;        // cycles that got a scan
  std::size_t no_scan = 0;      // cycles whose deadline passed without one
  std::size_t no_odometry = 0;  // scans dropped: the base had no valid state yet
  std::size_t updates = 0;      // estimates with updated = true (past the filter's gate)
  // Processor time spent in Localizer::update for those updates (the machine's steady clock,
  // not the robot's clock, which a replay or a simulation may run at any speed).
  std::chrono::steady_clock::duration update_time{};
};

enum class Cycle {
  Localized,   // a scan came and its estimate was published
  NoOdometry,  // a scan came, but the base had no valid state: nothing published
  NoScan,      // no scan before the deadline (a log-backed source: the log has ended)
};

class Loop {
 public:
  struct Parts {
    const io::Clock& clock;
    io::ScanSource& scans;
    io::BaseSource& base;
    Localizer& localizer;
    EstimateSink& estimates;
    io::DriveSink* drive = nullptr;  // null: nothing is driven (replay)
  };
  explicit Loop(Parts parts, LoopConfig config = {});

  Cycle step();
  const LoopStats& stats() const { return stats_; }

 private:
  void hold_still();

  Parts parts_;
  LoopConfig config_;
  io::Scan scan_;
  LoopStats stats_;
};

}  // namespace floorcast::robot
