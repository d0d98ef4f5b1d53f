#pragma once
// The telemetry CSV of `floorcast run --telemetry` (docs/formats.md#telemetry-csv) read back:
// the per-stage cycle statistics and the appendix's five cycle-time plots (Figures 27-31:
// sensors, LIDAR, localization, navigation, total), stacked in one PNG.
#include <array>
#include <filesystem>
#include <iosfwd>
#include <optional>
#include <string>
#include <vector>

#include "floorcast/picture/picture.hpp"

namespace floorcast::report {

inline constexpr std::size_t kStages = 5;
// The CSV's stage columns, in order, and their names on the plots.
inline constexpr std::array<const char*, kStages> kStageColumns{
    "sensors_ms", "lidar_ms", "localization_ms", "navigation_ms", "total_ms"};
inline constexpr std::array<const char*, kStages> kStageTitles{"sensors", "lidar", "localization",
                                                               "navigation", "total"};
// The goal for the whole cycle: p99 <= 20 ms (the line on the total's plot).
inline constexpr double kCycleTargetMs = 20.0;

struct TelemetryRow {
  double t_s = 0;
  std::array<double, kStages> ms{};
  bool scan = false, updated = false;
  int module = -1;  // -1: no module yet (no start pose)
};

// Every field validated: t finite and non-decreasing, stages finite and >= 0, scan and updated
// 0/1, module in -1..9999; errors name the file, line and column.
std::vector<TelemetryRow> read_telemetry(const std::filesystem::path& path);

// Nearest-rank percentile (the smallest value with at least p % of the values at or below it;
// Hyndman & Fan 1996, definition 1): always a value that occurred. `values` need not be sorted.
// Throws on an empty list or p outside [0, 100].
double percentile(std::vector<double> values, double p);

struct StageStats {
  double p50 = 0, p90 = 0, p99 = 0, max = 0;
};
struct TelemetryStats {
  std::size_t cycles = 0, scans = 0, updates = 0;
  double duration_s = 0;          // last t - first t
  std::optional<double> rate_hz;  // (cycles - 1) / duration; none with < 2 cycles or no time
  std::array<StageStats, kStages> stages{};
};
// Throws on an empty telemetry.
TelemetryStats telemetry_stats(const std::vector<TelemetryRow>& rows);
void print_telemetry_stats(std::ostream& out, const TelemetryStats& s);

// Five panels stacked (one per stage, ms against t in seconds; 1000 x 1310 pixels), ticks and
// labels on both axes, the 20 ms target on the total's panel (red), the data in blue.
picture::Canvas telemetry_plot(const std::vector<TelemetryRow>& rows);
// telemetry_plot written atomically; refuses a name that is not .png.
void plot_telemetry(const std::vector<TelemetryRow>& rows, const std::filesystem::path& png);

}  // namespace floorcast::report
