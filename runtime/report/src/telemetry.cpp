#include "floorcast/report/telemetry.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <ostream>

#include "floorcast/core/error.hpp"
#include "floorcast/picture/picture.hpp"
#include "floorcast/report/csv.hpp"
#include "plot_axes.hpp"

namespace floorcast::report {

std::vector<TelemetryRow> read_telemetry(const std::filesystem::path& path) {
  std::vector<std::string> columns{"t"};
  for (const char* c : kStageColumns) columns.emplace_back(c);
  for (const char* c : {"scan", "updated", "module"}) columns.emplace_back(c);
  CsvReader csv(path, columns);
  std::vector<TelemetryRow> rows;
  while (csv.next()) {
    TelemetryRow r;
    r.t_s = csv.number(0);
    if (!rows.empty() && r.t_s < rows.back().t_s)
      csv.fail_at(0, core::str_cat("time goes back (", r.t_s, " s after ", rows.back().t_s,
                                   " s on the line before)"));
    for (std::size_t s = 0; s < kStages; ++s) r.ms[s] = csv.number(1 + s, 0.0);
    r.scan = csv.flag(6);
    r.updated = csv.flag(7);
    r.module = csv.integer(8, -1, 9999);
    rows.push_back(r);
  }
  return rows;
}

double percentile(std::vector<double> values, double p) {
  if (values.empty()) core::fail("percentile of no values");
  if (!(p >= 0 && p <= 100)) core::fail("percentile ", p, " outside 0..100");
  std::sort(values.begin(), values.end());
  // Rank ceil(p/100 * n), 1-based; p = 0 is the minimum.
  const double rank = std::ceil(p / 100.0 * double(values.size()) - 1e-9);
  const std::size_t i = rank < 1 ? 0 : std::size_t(rank) - 1;
  return values[std::min(i, values.size() - 1)];
}

TelemetryStats telemetry_stats(const std::vector<TelemetryRow>& rows) {
  if (rows.empty()) core::fail("telemetry: no cycles");
  TelemetryStats s;
  s.cycles = rows.size();
  for (const auto& r : rows) {
    s.scans += r.scan;
    s.updates += r.updated;
  }
  s.duration_s = rows.back().t_s - rows.front().t_s;
  if (rows.size() >= 2 && s.duration_s > 0) s.rate_hz = double(rows.size() - 1) / s.duration_s;
  std::vector<double> v(rows.size());
  for (std::size_t k = 0; k < kStages; ++k) {
    for (std::size_t i = 0; i < rows.size(); ++i) v[i] = rows[i].ms[k];
    s.stages[k] = {percentile(v, 50), percentile(v, 90), percentile(v, 99),
                   *std::max_element(v.begin(), v.end())};
  }
  return s;
}

void print_telemetry_stats(std::ostream& out, const TelemetryStats& s) {
  char line[160];
  std::snprintf(line, sizeof line, "%-14s %9s %9s %9s %9s\n", "stage (ms)", "p50", "p90", "p99",
                "max");
  out << line;
  for (std::size_t k = 0; k < kStages; ++k) {
    const auto& st = s.stages[k];
    std::snprintf(line, sizeof line, "%-14s %9.3f %9.3f %9.3f %9.3f\n", kStageTitles[k], st.p50,
                  st.p90, st.p99, st.max);
    out << line;
  }
  std::snprintf(line, sizeof line, "cycles %zu over %.2f s: ", s.cycles, s.duration_s);
  out << line;
  if (s.rate_hz) {
    std::snprintf(line, sizeof line, "%.2f Hz", *s.rate_hz);
    out << line;
  } else {
    out << "rate unknown (fewer than two cycles or no time between them)";
  }
  std::snprintf(line, sizeof line, "; %zu with a scan, %zu filter updates\n", s.scans, s.updates);
  out << line;
}

picture::Canvas telemetry_plot(const std::vector<TelemetryRow>& rows) {
  if (rows.empty()) core::fail("telemetry: no rows to plot");
  constexpr int kWidth = 1000, kPanelHeight = 190, kLeft = 70, kRight = 20, kTop = 30, kBottom = 40;
  picture::Canvas canvas(kWidth, int(kStages) * (kPanelHeight + kTop + kBottom) + 10);
  const Ticks xt = nice_ticks(rows.front().t_s, rows.back().t_s, 10);
  std::vector<double> xs(rows.size()), ys(rows.size());
  for (std::size_t i = 0; i < rows.size(); ++i) xs[i] = rows[i].t_s;
  for (std::size_t k = 0; k < kStages; ++k) {
    double top = 0;
    for (std::size_t i = 0; i < rows.size(); ++i) top = std::max(top, ys[i] = rows[i].ms[k]);
    const bool total = k + 1 == kStages;
    if (total) top = std::max(top, kCycleTargetMs * 1.1);
    if (top <= 0) top = 1;
    const int y0 = int(k) * (kPanelHeight + kTop + kBottom) + kTop;
    Panel panel(canvas, kLeft, y0, kWidth - kRight, y0 + kPanelHeight, xt, nice_ticks(0, top, 4));
    panel.draw_axes(std::string(kStageTitles[k]) + " (ms)", "t (s)");
    if (total) panel.hline(kCycleTargetMs, picture::kRed, "20 ms target");
    panel.polyline(xs, ys, picture::kBlue);
  }
  return canvas;
}

void plot_telemetry(const std::vector<TelemetryRow>& rows, const std::filesystem::path& png) {
  picture::write_png(telemetry_plot(rows), png);
}

}  // namespace floorcast::report
