#pragma once
// track.csv (header `t,x,y,theta`, one row per scan: seconds, metres and radians in the map
// frame; optionally followed by the estimate's covariance and health,
// `cov_xx,cov_xy,cov_yy,cov_thth,lost` in m^2, m^2, m^2, rad^2 and [0, 1], docs/formats.md)
// and the evaluation of a track against a reference.
#include <filesystem>
#include <iosfwd>
#include <optional>
#include <string_view>
#include <vector>

#include "floorcast/core/limits.hpp"
#include "floorcast/core/pose.hpp"
#include "floorcast/core/time.hpp"

namespace floorcast::logs {

// The estimate's uncertainty and health at a row (the optional columns).
struct TrackHealth {
  double cov_xx = 0, cov_xy = 0, cov_yy = 0;  // m^2, of the position
  double cov_thth = 0;                        // rad^2, of the heading
  double lost = 0;                            // the filter's health in [0, 1] (1: lost)
};

struct TrackRow {
  // A constructor, not an aggregate: the many `{stamp, pose}` rows need no third initializer.
  TrackRow() = default;
  TrackRow(core::TimePoint t, core::Pose2 p, std::optional<TrackHealth> h = std::nullopt)
      : stamp(t), pose(p), health(h) {}
  core::TimePoint stamp;  // the scan's
  core::Pose2 pose;
  std::optional<TrackHealth> health;  // written only with TrackColumns::WithHealth
};

enum class TrackColumns {
  Pose,        // t,x,y,theta
  WithHealth,  // t,x,y,theta,cov_xx,cov_xy,cov_yy,cov_thth,lost (a row without health: zeros)
};
inline constexpr std::string_view kTrackHeader = "t,x,y,theta";
inline constexpr std::string_view kTrackHealthHeader =
    "t,x,y,theta,cov_xx,cov_xy,cov_yy,cov_thth,lost";

void write_track(std::ostream& out, const std::vector<TrackRow>& rows,
                 TrackColumns columns = TrackColumns::Pose);
// One line, as write_track.
void write_track_row(std::ostream& out, const TrackRow& row,
                     TrackColumns columns = TrackColumns::Pose);
void write_track_file(const std::filesystem::path& path, const std::vector<TrackRow>& rows,
                      TrackColumns columns = TrackColumns::Pose);
// Reads either form (the header says which); rows of the long form carry their health.
std::vector<TrackRow> read_track(std::istream& in, std::string_view name);
std::vector<TrackRow> read_track_file(const std::filesystem::path& path);

// eval's time window (--max-dt), checked in seconds before it becomes a Duration.
inline constexpr core::Quantity kMaxDt{"time window", "s", 0.0, 86400.0, false};

struct EvalOptions {
  core::Duration max_dt = std::chrono::milliseconds(50);  // a track row matches the reference row
                                                          // nearest in time, when within this
  double converged_position_m = 0.3;                  // converged: error below both thresholds...
  double converged_heading_rad = 0.1745329251994330;  // 10 degrees
  int converged_hold = 5;                             // ...for this many consecutive rows
  double lost_position_m = 1.0;  // after convergence, rows beyond this count as lost
  // The headline figure (issue 14, and the MRPT peer's in the dataset README): the RMSE over
  // the matched rows after the first skip_fraction of them, whether or not the filter had
  // converged by then, so that a slow convergence costs rather than hides.
  double skip_fraction = 0.1;
  // Throws floorcast::core::Error naming the option (as `floorcast eval` spells it) and its
  // valid range: max_dt 0..86400 s, positions 0.1 mm..1 km, heading 0.001..180 deg, hold >= 1.
  void validate() const;
};

struct EvalResult {
  std::size_t rows = 0;     // track rows
  std::size_t matched = 0;  // with a reference row within max_dt
  bool converged = false;
  std::size_t rows_to_converge = 0;   // matched rows before the converged stretch starts
  core::Duration time_to_converge{};  // from the first matched row
  // Over the matched rows from convergence on:
  std::size_t evaluated = 0;
  double position_rmse_m = 0.0;
  double heading_rmse_rad = 0.0;
  double max_position_error_m = 0.0;
  double max_heading_error_rad = 0.0;
  core::Duration time_lost{};  // duration of rows with position error > lost_position_m
  std::size_t rows_lost = 0;
  // Over the matched rows after the first skip_fraction of them (converged or not):
  std::size_t skipped = 0;  // the rows left out, floor(skip_fraction * matched)
  std::size_t evaluated_after_skip = 0;
  double position_rmse_after_skip_m = 0.0;
  double heading_rmse_after_skip_rad = 0.0;
  double skip_fraction = 0.1;
};

// Validates `options` first. eval exits non-zero when `evaluated` is 0 (nothing converged).
EvalResult evaluate_track(const std::vector<TrackRow>& track,
                          const std::vector<TrackRow>& reference, const EvalOptions& options = {});
void print_eval(std::ostream& out, const EvalResult& r);

}  // namespace floorcast::logs
