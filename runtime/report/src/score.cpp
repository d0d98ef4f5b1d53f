#include "floorcast/report/score.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <numbers>
#include <ostream>
#include <set>

#include "floorcast/core/error.hpp"
#include "floorcast/picture/picture.hpp"
#include "floorcast/picture/text.hpp"
#include "floorcast/report/csv.hpp"

namespace floorcast::report {
namespace {

constexpr double kDeg = 180.0 / std::numbers::pi;

std::vector<PoseRow> read_poses(const std::filesystem::path& path, bool truth) {
  CsvReader csv(path, {"t", "module", "x", "y", "theta"});
  std::vector<PoseRow> rows;
  while (csv.next()) {
    PoseRow r;
    r.t_s = csv.number(0);
    if (!rows.empty() && (truth ? r.t_s <= rows.back().t_s : r.t_s < rows.back().t_s))
      csv.fail_at(0, core::str_cat("time ", r.t_s, " s is not after ", rows.back().t_s,
                                   " s on the line before", truth ? "" : " (goes back)"));
    r.module = csv.integer(1, truth ? 0 : -1, 9999);
    const bool blank = csv.empty(2) && csv.empty(3) && csv.empty(4);
    if (blank && truth) csv.fail_at(2, "the truth has no pose on this line");
    if (blank) {
      r.has_pose = false;
    } else {
      r.pose = {csv.number(2), csv.number(3), csv.number(4)};
      if (r.module < 0) csv.fail_at(1, "a pose needs a module (got -1)");
    }
    rows.push_back(r);
  }
  return rows;
}

double lerp_angle(double a, double b, double s) {
  return core::wrap_angle(a + s * core::angle_diff(b, a));
}

}  // namespace

std::vector<PoseRow> read_truth(const std::filesystem::path& path) {
  return read_poses(path, true);
}
std::vector<PoseRow> read_estimate(const std::filesystem::path& path) {
  return read_poses(path, false);
}

std::vector<EventRow> read_events(const std::filesystem::path& path) {
  CsvReader csv(path, {"t", "kind", "detail"}, true);
  std::vector<EventRow> rows;
  while (csv.next()) {
    EventRow e;
    e.t_s = csv.number(0);
    const auto kind = csv.field(1);
    if (kind.empty() || kind.find_first_not_of("abcdefghijklmnopqrstuvwxyz_") != kind.npos)
      csv.fail_at(
          1, core::str_cat("expected an event kind (a-z and _), got '", std::string(kind), "'"));
    e.kind = kind;
    e.detail = csv.field(2);
    rows.push_back(std::move(e));
  }
  return rows;
}

Resampled resample_truth(const std::vector<PoseRow>& truth, double t, int module,
                         double max_gap_s) {
  Resampled r;
  if (truth.empty() || t < truth.front().t_s || t > truth.back().t_s) return r;
  // b: the first row after t; a = b - 1 has t_a <= t.
  const auto b =
      std::size_t(std::upper_bound(truth.begin(), truth.end(), t,
                                   [](double v, const PoseRow& row) { return v < row.t_s; }) -
                  truth.begin());
  const PoseRow& A = truth[b - 1];
  if (A.t_s == t || b == truth.size()) {  // on a row (the last row is only reached exactly)
    if (A.module != module) return {Resampled::Kind::module_error, {}};
    return {Resampled::Kind::matched, A.pose};
  }
  const PoseRow& B = truth[b];
  if (B.t_s - A.t_s > max_gap_s) return r;
  const bool in_a = A.module == module, in_b = B.module == module;
  if (in_a && in_b) {
    const double s = (t - A.t_s) / (B.t_s - A.t_s);
    return {Resampled::Kind::matched,
            {A.pose.x + s * (B.pose.x - A.pose.x), A.pose.y + s * (B.pose.y - A.pose.y),
             lerp_angle(A.pose.theta, B.pose.theta, s)}};
  }
  if (in_a) return {Resampled::Kind::matched, A.pose};
  if (in_b) return {Resampled::Kind::matched, B.pose};
  return {Resampled::Kind::module_error, {}};
}

namespace {

// The first estimate row after t_kidnap within o.recovered_m of the truth from which every
// row (with a pose, truth matched) stays within it for o.recovered_hold_s; none: not recovered.
std::optional<double> recovery_time(const ScoreInputs& in, double t_kidnap, const ScoreOptions& o) {
  std::optional<double> since;
  for (const auto& e : in.estimate) {
    if (e.t_s <= t_kidnap || !e.has_pose) continue;
    const Resampled t = resample_truth(in.truth, e.t_s, e.module, o.max_gap_s);
    const bool near = t.kind == Resampled::Kind::matched &&
                      std::hypot(e.pose.x - t.pose.x, e.pose.y - t.pose.y) <= o.recovered_m;
    if (!near) {
      if (t.kind != Resampled::Kind::outside) since.reset();
      continue;
    }
    if (!since) since = e.t_s;
    if (e.t_s - *since >= o.recovered_hold_s) return since;
  }
  return std::nullopt;
}

}  // namespace

Score score_run(const ScoreInputs& in, const ScoreOptions& o) {
  Score s;
  std::set<int> modules;
  for (const auto& r : in.truth) modules.insert(r.module);
  std::vector<double> pos, head, at;  // per matched row: errors and time
  for (const auto& e : in.estimate) {
    ++s.rows;
    if (!e.has_pose) continue;
    ++s.estimated;
    modules.insert(e.module);
    const Resampled t = resample_truth(in.truth, e.t_s, e.module, o.max_gap_s);
    switch (t.kind) {
      case Resampled::Kind::matched:
        ++s.matched;
        pos.push_back(std::hypot(e.pose.x - t.pose.x, e.pose.y - t.pose.y));
        head.push_back(std::abs(core::angle_diff(e.pose.theta, t.pose.theta)));
        at.push_back(e.t_s);
        break;
      case Resampled::Kind::module_error:
        ++s.module_errors;
        break;
      case Resampled::Kind::outside:
        ++s.outside_truth;
        break;
    }
  }
  s.modules.assign(modules.begin(), modules.end());
  if (!pos.empty()) s.median_error_m = percentile(pos, 50);
  s.converged = s.rows > 0 && s.matched > 0 &&
                double(s.estimated) >= o.min_estimated_share * double(s.rows) &&
                double(s.matched) >= o.min_matched_share * double(s.estimated) &&
                *s.median_error_m <= o.converged_median_m;
  // RMSE of position and heading, and the largest position error, over the matched rows that
  // `take` keeps (none kept: nothing).
  const auto statistics = [&](auto take, std::optional<double>& rmse_m,
                              std::optional<double>& rmse_deg, std::optional<double>& max_m) {
    double sp = 0, sh = 0, mx = 0;
    std::size_t n = 0;
    for (std::size_t i = 0; i < pos.size(); ++i) {
      if (!take(at[i])) continue;
      sp += pos[i] * pos[i];
      sh += head[i] * head[i];
      mx = std::max(mx, pos[i]);
      ++n;
    }
    if (n == 0) return;
    rmse_m = std::sqrt(sp / double(n));
    rmse_deg = std::sqrt(sh / double(n)) * kDeg;
    max_m = mx;
  };
  if (s.converged) statistics([](double) { return true; }, s.rmse_m, s.rmse_deg, s.max_error_m);

  // The run's interval: its start event (or first estimate row) to its arrival (or last row).
  std::optional<double> t0, t1;
  if (!in.estimate.empty()) t0 = in.estimate.front().t_s, t1 = in.estimate.back().t_s;
  if (in.events) {
    for (const auto& e : *in.events)
      if (e.kind == "start") {
        t0 = e.t_s;
        break;
      }
    for (const auto& e : *in.events)
      if (e.kind == "arrived" && (!t0 || e.t_s >= *t0)) {
        s.arrived = true;
        t1 = e.t_s;
        break;
      }
    for (const auto& e : *in.events) s.lost_events += e.kind == "lost";
  }
  if (t0 && t1 && *t1 >= *t0) s.duration_s = *t1 - *t0;
  for (std::size_t i = 1; i < in.truth.size(); ++i) {
    const auto &a = in.truth[i - 1], &b = in.truth[i];
    if (a.module != b.module || b.t_s - a.t_s > o.max_gap_s) continue;
    if (s.duration_s && (a.t_s < *t0 || b.t_s > *t1)) continue;
    s.distance_m += std::hypot(b.pose.x - a.pose.x, b.pose.y - a.pose.y);
  }
  if (in.sim_events) {
    std::size_t n = 0;
    for (const auto& e : *in.sim_events) n += e.kind == "bump";
    s.bumps = n;
  }
  // Kidnaps: each one's recovery, and the losses no kidnap explains.
  std::vector<std::pair<double, double>> explained;  // kidnap to recovery (or to the end)
  bool all_recovered = true;
  double slowest = 0;
  std::size_t slowest_scans = 0;
  if (in.sim_events) {
    for (const auto& k : *in.sim_events) {
      if (k.kind != "kidnap") continue;
      ++s.kidnaps;
      const std::optional<double> back = recovery_time(in, k.t_s, o);
      // From the last truth row before the kidnap: an estimate row between it and the first
      // row after is scored against a truth interpolated across the jump.
      const auto after = std::lower_bound(in.truth.begin(), in.truth.end(), k.t_s,
                                          [](const PoseRow& r, double t) { return r.t_s < t; });
      const double from = after == in.truth.begin() ? k.t_s : std::prev(after)->t_s;
      explained.emplace_back(from, back.value_or(std::numeric_limits<double>::infinity()));
      if (!back) {
        all_recovered = false;
        continue;
      }
      std::size_t scans = 0;
      if (in.telemetry)
        for (const auto& r : *in.telemetry) scans += r.scan && r.t_s > k.t_s && r.t_s <= *back;
      if (*back - k.t_s >= slowest) {
        slowest = *back - k.t_s;
        slowest_scans = scans;
      }
    }
  }
  if (s.kidnaps > 0 && all_recovered) {
    s.kidnap_recovery_s = slowest;
    if (in.telemetry) s.kidnap_recovery_scans = slowest_scans;
  }
  const auto outside_kidnaps = [&](double t) {
    return std::none_of(explained.begin(), explained.end(),
                        [&](auto& w) { return t >= w.first && t <= w.second; });
  };
  if (in.events)
    for (const auto& e : *in.events)
      if (e.kind == "lost" && outside_kidnaps(e.t_s)) ++s.lost_events_unexplained;
  if (s.converged && s.kidnaps > 0)
    statistics(outside_kidnaps, s.tracked_rmse_m, s.tracked_rmse_deg, s.tracked_max_error_m);
  if (in.telemetry && !in.telemetry->empty()) {
    std::vector<double> total;
    for (const auto& r : *in.telemetry) total.push_back(r.ms[kStages - 1]);
    s.cycle_p50_ms = percentile(total, 50);
    s.cycle_p99_ms = percentile(total, 99);
  }
  return s;
}

namespace {
std::string num(const std::optional<double>& v, int decimals) {
  if (!v) return "null";
  char b[64];
  std::snprintf(b, sizeof b, "%.*f", decimals, *v);
  return b;
}
}  // namespace

std::string summary_json(const Score& s) {
  std::string j = "{\n";
  auto add = [&](const char* key, const std::string& value, bool last = false) {
    j += core::str_cat("  \"", key, "\": ", value, last ? "\n" : ",\n");
  };
  add("arrived", s.arrived ? "true" : "false");
  add("duration_s", num(s.duration_s, 3));
  add("distance_m", num(s.distance_m, 3));
  add("rmse_m", num(s.rmse_m, 4));
  add("rmse_deg", num(s.rmse_deg, 3));
  add("max_error_m", num(s.max_error_m, 4));
  add("lost_events", std::to_string(s.lost_events));
  add("bumps", s.bumps ? std::to_string(*s.bumps) : "null");
  add("cycle_p50_ms", num(s.cycle_p50_ms, 3));
  add("cycle_p99_ms", num(s.cycle_p99_ms, 3));
  add("converged", s.converged ? "true" : "false");
  add("rows", std::to_string(s.rows));
  add("rows_estimated", std::to_string(s.estimated));
  add("rows_matched", std::to_string(s.matched));
  add("module_errors", std::to_string(s.module_errors));
  add("rows_outside_truth", std::to_string(s.outside_truth));
  add("median_error_m", num(s.median_error_m, 4));
  add("kidnaps", std::to_string(s.kidnaps));
  add("kidnap_recovery_s", num(s.kidnap_recovery_s, 3));
  add("kidnap_recovery_scans",
      s.kidnap_recovery_scans ? std::to_string(*s.kidnap_recovery_scans) : "null");
  add("lost_events_unexplained", std::to_string(s.lost_events_unexplained));
  add("tracked_rmse_m", num(s.tracked_rmse_m, 4));
  add("tracked_rmse_deg", num(s.tracked_rmse_deg, 3));
  add("tracked_max_error_m", num(s.tracked_max_error_m, 4));
  std::string m = "[";
  for (std::size_t i = 0; i < s.modules.size(); ++i)
    m += (i ? ", " : "") + std::to_string(s.modules[i]);
  add("modules", m + "]", true);
  return j + "}\n";
}

void print_score(std::ostream& out, const Score& s) {
  auto row = [&](const char* key, const std::string& value) {
    char b[160];
    std::snprintf(b, sizeof b, "%-16s %s\n", key, value.c_str());
    out << b;
  };
  auto opt = [](const std::optional<double>& v, int decimals) {
    return v ? num(v, decimals) : std::string("-");
  };
  row("arrived", s.arrived ? "yes" : "no");
  row("duration_s", opt(s.duration_s, 2));
  row("distance_m", num(s.distance_m, 2));
  row("converged", s.converged ? "yes" : "no (no error statistics)");
  row("rmse_m", opt(s.rmse_m, 4));
  row("rmse_deg", opt(s.rmse_deg, 3));
  row("max_error_m", opt(s.max_error_m, 4));
  row("lost_events", std::to_string(s.lost_events));
  if (s.kidnaps > 0) {
    row("kidnaps", std::to_string(s.kidnaps));
    row("kidnap_recovery",
        s.kidnap_recovery_s
            ? core::str_cat(num(s.kidnap_recovery_s, 2), " s",
                            s.kidnap_recovery_scans
                                ? core::str_cat(", ", *s.kidnap_recovery_scans, " scans")
                                : std::string())
            : std::string("not recovered"));
    row("lost_unexplained", std::to_string(s.lost_events_unexplained));
    row("tracked_rmse",
        s.tracked_rmse_m
            ? core::str_cat(num(s.tracked_rmse_m, 4), " m, ", num(s.tracked_rmse_deg, 3),
                            " deg, max ", num(s.tracked_max_error_m, 4), " m (outside kidnaps)")
            : std::string("-"));
  }
  row("bumps", s.bumps ? std::to_string(*s.bumps) : "- (no simulator events)");
  row("cycle_p50_ms", opt(s.cycle_p50_ms, 3));
  row("cycle_p99_ms", opt(s.cycle_p99_ms, 3));
  row("estimate rows",
      core::str_cat(s.rows, " (", s.estimated, " with a pose: ", s.matched, " matched, ",
                    s.module_errors, " module errors, ", s.outside_truth, " outside the truth)"));
}

picture::Canvas trajectory_plot(const artifacts::OccupancyGrid& grid, int module,
                                const std::vector<PoseRow>& truth,
                                const std::vector<PoseRow>& estimate, double max_gap_s) {
  using namespace picture;
  const auto& g = grid.geometry();
  const core::Vec2 size{g.width_m(), g.height_m()};
  const double ppm = MapCanvas::fit_scale(size, 1000);
  const int w = std::max(1, int(std::ceil(size.x * ppm))),
            h = std::max(1, int(std::ceil(size.y * ppm)));
  constexpr int kHeader = kTrajectoryHeader;
  Canvas canvas(w, h + kHeader, kWhite);
  // The map: each pixel shows the cell under its centre.
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x) {
      const core::Vec2 m{g.origin_m().x + (x + 0.5) / ppm, g.origin_m().y + (h - y - 0.5) / ppm};
      const auto c = g.cell_of(m);
      if (!g.contains(c)) continue;
      const auto v = grid.at(c);
      canvas.set(x, kHeader + y,
                 v == artifacts::Cell::Occupied ? kBlack
                 : v == artifacts::Cell::Free   ? kWhite
                                                : kLightGrey);
    }
  MapCanvas map(canvas, g.origin_m(), ppm);
  auto track = [&](const std::vector<PoseRow>& rows, Rgb colour, int thickness) {
    const PoseRow* prev = nullptr;
    const PoseRow *first = nullptr, *last = nullptr;
    for (const auto& r : rows) {
      if (!r.has_pose || r.module != module) {
        prev = nullptr;
        continue;
      }
      if (!first) first = &r;
      last = &r;
      if (prev && r.t_s - prev->t_s <= max_gap_s)
        map.line({prev->pose.x, prev->pose.y}, {r.pose.x, r.pose.y}, colour, thickness);
      prev = &r;
    }
    if (first) map.disc({first->pose.x, first->pose.y}, 5, colour);
    if (last) map.circle({last->pose.x, last->pose.y}, 7, colour);
  };
  // The truth broad beneath, the estimate thin on top: both stay visible where they agree.
  track(truth, kGreen, 4);
  track(estimate, kRed, 1);
  canvas.rect(0, 0, w - 1, kHeader - 1, kWhite);
  char title[64];
  std::snprintf(title, sizeof title, "module %02d", module);
  draw_text(canvas, 8, 6, title, kBlack, 2);
  int x = 8;
  draw_text(canvas, x, 26, "truth", kGreen);
  x += text_width("truth ") + 8;
  draw_text(canvas, x, 26, "estimate", kRed);
  // A scale bar: the longest of 0.5, 1, 2, 5, 10, 20, 50 m that fits in 150 pixels.
  double bar = 0.5;
  for (const double b : {1.0, 2.0, 5.0, 10.0, 20.0, 50.0})
    if (b * ppm <= 150) bar = b;
  const double x1 = w - 10, x0 = x1 - bar * ppm;
  canvas.line(x0, 32, x1, 32, kBlack, 2);
  canvas.line(x0, 28, x0, 36, kBlack);
  canvas.line(x1, 28, x1, 36, kBlack);
  char label[32];
  std::snprintf(label, sizeof label, bar < 1 ? "%.1f m" : "%.0f m", bar);
  draw_text(canvas, int(x1) - text_width(label), 16, label, kBlack);
  return canvas;
}

void plot_trajectories(const artifacts::OccupancyGrid& grid, int module,
                       const std::vector<PoseRow>& truth, const std::vector<PoseRow>& estimate,
                       const std::filesystem::path& png, double max_gap_s) {
  picture::write_png(trajectory_plot(grid, module, truth, estimate, max_gap_s), png);
}

}  // namespace floorcast::report
