#pragma once
// Scoring a run against the simulator's truth (`floorcast score`, issue 12's "Demo scoring";
// docs/formats.md#scores): the truth resampled at the estimate's times within the same module,
// the pose errors, arrival, lost events, bumps and the cycle percentiles, as summary.json, a
// table, and one picture per module of both trajectories on the module's grid.
#include <filesystem>
#include <iosfwd>
#include <optional>
#include <string>
#include <vector>

#include "floorcast/artifacts/occupancy_grid.hpp"
#include "floorcast/core/pose.hpp"
#include "floorcast/picture/picture.hpp"
#include "floorcast/report/telemetry.hpp"

namespace floorcast::report {

// A row of truth.csv or estimate.csv (header t,module,x,y,theta; seconds, module id, metres,
// metres, radians in that module's map frame). An estimate row may leave x, y and theta all
// empty: a cycle without an estimate (not yet localized).
struct PoseRow {
  double t_s = 0;
  int module = -1;
  bool has_pose = true;
  core::Pose2 pose;
};
// Truth: every pose present, t strictly increasing. Estimate: t non-decreasing, empty poses
// allowed. Errors name file, line and column.
std::vector<PoseRow> read_truth(const std::filesystem::path& path);
std::vector<PoseRow> read_estimate(const std::filesystem::path& path);

// events.csv of both processes: t,kind,detail (detail is free text, commas allowed).
struct EventRow {
  double t_s = 0;
  std::string kind, detail;
};
std::vector<EventRow> read_events(const std::filesystem::path& path);

// The truth at time t in `module`'s frame.
struct Resampled {
  enum class Kind {
    matched,       // pose set
    module_error,  // the truth is in another module at t
    outside,       // t before the first or after the last truth row, or in a gap > max_gap_s
  };
  Kind kind = Kind::outside;
  core::Pose2 pose;
};
// Linear between the two truth rows around t, the heading along the shorter arc, when both are
// in `module`; when only one of them is (the robot crossed a door between them), that row's
// pose; when neither is, a module error. `truth` sorted by t (read_truth checks it).
Resampled resample_truth(const std::vector<PoseRow>& truth, double t_s, int module,
                         double max_gap_s);

struct ScoreOptions {
  double max_gap_s = 1.0;  // truth rows further apart than this are not interpolated between
  // Converged requires an estimate on at least this share of the estimate's rows, truth matched
  // (same module) for at least this share of those, and a median position error below
  // converged_median_m: otherwise the run never localized (or localized somewhere else) and
  // no error statistics are reported.
  double min_estimated_share = 0.5;
  double min_matched_share = 0.5;
  double converged_median_m = 0.5;
  // A kidnap (the simulator's `kidnap` event) is recovered at the first estimate row after it
  // within recovered_m of the truth from which every row stays within for recovered_hold_s.
  double recovered_m = 0.3;
  double recovered_hold_s = 5.0;
};

struct ScoreInputs {
  std::vector<PoseRow> truth, estimate;
  std::optional<std::vector<TelemetryRow>> telemetry;
  std::optional<std::vector<EventRow>> events, sim_events;  // the run's, the simulator's
};

struct Score {
  bool arrived = false;              // the run's events have an `arrived`
  std::optional<double> duration_s;  // start (or first estimate) to arrived (or last estimate)
  double distance_m = 0;             // true path length over that interval, within modules
  bool converged = false;
  std::optional<double> rmse_m, rmse_deg, max_error_m;  // only when converged
  std::size_t lost_events = 0;                          // the run's `lost` events
  std::optional<std::size_t> bumps;                     // the simulator's `bump` events
  std::optional<double> cycle_p50_ms, cycle_p99_ms;     // total_ms, nearest rank
  // The accounting behind them: every estimate row is in exactly one of estimated's parts or
  // without a pose: rows = (rows - estimated) + matched + module_errors + outside_truth.
  std::size_t rows = 0, estimated = 0, matched = 0, module_errors = 0, outside_truth = 0;
  std::optional<double> median_error_m;  // over the matched rows, converged or not
  std::vector<int> modules;              // in truth or estimate, ascending
  // The simulator's kidnaps: how many, and the slowest recovery (null when one never
  // recovered or there was none): seconds and the scans the telemetry saw meanwhile.
  std::size_t kidnaps = 0;
  std::optional<double> kidnap_recovery_s;
  std::optional<std::size_t> kidnap_recovery_scans;
  // The run's `lost` events outside every kidnap's interval to its recovery (the goal: none).
  std::size_t lost_events_unexplained = 0;
  // With kidnaps and converged: the error statistics over the rows outside every kidnap's
  // interval to its recovery (the tracking's accuracy; rmse_m above includes the rows that
  // followed the old track until the loss was noticed, metres off by the kidnap's distance).
  std::optional<double> tracked_rmse_m, tracked_rmse_deg, tracked_max_error_m;
};

Score score_run(const ScoreInputs& in, const ScoreOptions& options = {});
// summary.json: the contract's keys first, then the accounting; null where there is no value.
std::string summary_json(const Score& s);
void print_score(std::ostream& out, const Score& s);

// The module's grid (free white, occupied black, unknown grey), the truth in green and the
// estimate in red (both in the module's frame, broken where a row is in another module or the
// rows are more than max_gap_s apart), start disc and end ring, a title and a legend above the
// map (kTrajectoryHeader pixels); the map at most 1000 pixels on its longer side.
inline constexpr int kTrajectoryHeader = 40;
picture::Canvas trajectory_plot(const artifacts::OccupancyGrid& grid, int module,
                                const std::vector<PoseRow>& truth,
                                const std::vector<PoseRow>& estimate, double max_gap_s = 1.0);
// trajectory_plot written atomically.
void plot_trajectories(const artifacts::OccupancyGrid& grid, int module,
                       const std::vector<PoseRow>& truth, const std::vector<PoseRow>& estimate,
                       const std::filesystem::path& png, double max_gap_s = 1.0);

}  // namespace floorcast::report
