#include "floorcast/logs/track.hpp"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <fstream>
#include <istream>
#include <ostream>
#include <sstream>

#include "floorcast/core/atomic_file.hpp"
#include "floorcast/core/error.hpp"
#include "floorcast/core/file_io.hpp"
#include "floorcast/core/limits.hpp"

namespace floorcast::logs {

void write_track_row(std::ostream& out, const TrackRow& r, TrackColumns columns) {
  char buf[320];
  int n = std::snprintf(buf, sizeof buf, "%.6f,%.6f,%.6f,%.6f", core::to_seconds(r.stamp), r.pose.x,
                        r.pose.y, r.pose.theta);
  if (columns == TrackColumns::WithHealth) {
    // Variances in %.9g: a converged cloud's 1e-6 m^2 would print as 0.000001 in %.6f.
    const TrackHealth h = r.health.value_or(TrackHealth{});
    n += std::snprintf(buf + n, sizeof buf - std::size_t(n), ",%.9g,%.9g,%.9g,%.9g,%.6f", h.cov_xx,
                       h.cov_xy, h.cov_yy, h.cov_thth, h.lost);
  }
  out << std::string_view(buf, std::size_t(n)) << '\n';
}

void write_track(std::ostream& out, const std::vector<TrackRow>& rows, TrackColumns columns) {
  out << (columns == TrackColumns::WithHealth ? kTrackHealthHeader : kTrackHeader) << '\n';
  for (const auto& r : rows) write_track_row(out, r, columns);
}

void write_track_file(const std::filesystem::path& path, const std::vector<TrackRow>& rows,
                      TrackColumns columns) {
  std::ostringstream out;
  write_track(out, rows, columns);
  core::write_file_atomically(path, out.str());
}

std::vector<TrackRow> read_track(std::istream& in, std::string_view name) {
  std::string line;
  std::size_t n = 0;
  if (!std::getline(in, line)) core::fail(name, ": empty track (expected the header t,x,y,theta)");
  ++n;
  if (!line.empty() && line.back() == '\r') line.pop_back();
  // A spreadsheet's "CSV UTF-8" starts with a byte-order mark.
  if (line.starts_with("\xEF\xBB\xBF")) line.erase(0, 3);
  const bool long_form = line == kTrackHealthHeader;
  if (line != kTrackHeader && !long_form)
    core::fail(name, ":1: header is '", line, "', expected '", kTrackHeader, "' or '",
               kTrackHealthHeader, "'");
  const int columns = long_form ? 9 : 4;
  std::vector<TrackRow> rows;
  while (std::getline(in, line)) {
    ++n;
    if (!line.empty() && line.back() == '\r') line.pop_back();
    if (line.empty()) continue;
    double v[9];
    const char* p = line.data();
    const char* end = line.data() + line.size();
    for (int k = 0; k < columns; ++k) {
      const auto [q, ec] = std::from_chars(p, end, v[k]);
      if (ec != std::errc() || !std::isfinite(v[k]) ||
          (k < columns - 1 ? (q == end || *q != ',') : q != end))
        core::fail(name, ":", n, ": expected ", long_form ? "nine" : "four", " numbers ",
                   long_form ? kTrackHealthHeader : kTrackHeader, ", got '", line, "'");
      if (k == 0 && !core::limits::kTimeStamp.contains(v[0]))
        core::limits::kTimeStamp.check(v[0], core::str_cat(name, ":", n, ": t"));
      p = q + 1;
    }
    TrackRow row{core::time_at(v[0]), {v[1], v[2], v[3]}, std::nullopt};
    if (long_form) {
      // A variance is >= 0 and the health a probability: anything else is not a track of ours.
      if (v[4] < 0 || v[6] < 0 || v[7] < 0 || !(v[8] >= 0 && v[8] <= 1))
        core::fail(name, ":", n, ": negative variance or lost outside [0, 1] in '", line, "'");
      row.health = TrackHealth{v[4], v[5], v[6], v[7], v[8]};
    }
    rows.push_back(row);
  }
  return rows;
}

std::vector<TrackRow> read_track_file(const std::filesystem::path& path) {
  std::istringstream in(core::read_file(path));
  return read_track(in, path.string());
}

void EvalOptions::validate() const {
  // The thresholds are lengths and angles on the floor (limits.hpp), the time window a duration
  // of at most a day: a negative or NaN window matched nothing and scored the run as perfect.
  constexpr core::Quantity kHeading{"heading error", "deg", 1e-3, 180.0, false};
  constexpr core::Quantity kHold{"row count", "", 1.0, 1e9, false};
  const core::Quantity positive_length{
      core::limits::kFloorLength.name, core::limits::kFloorLength.unit,
      core::limits::kFloorLength.min, core::limits::kFloorLength.max, false};
  kMaxDt.check(core::to_seconds(max_dt), "eval: --max-dt");
  positive_length.check(converged_position_m, "eval: --converged-position");
  kHeading.check(converged_heading_rad * 180.0 / 3.14159265358979323846,
                 "eval: --converged-heading");
  kHold.check(double(converged_hold), "eval: --converged-hold");
  positive_length.check(lost_position_m, "eval: --lost-position");
  constexpr core::Quantity kFraction{"fraction", "", 0.0, 0.99, false};
  kFraction.check(skip_fraction, "eval: skip_fraction");
}

EvalResult evaluate_track(const std::vector<TrackRow>& track, const std::vector<TrackRow>& ref_in,
                          const EvalOptions& o) {
  o.validate();
  // Real logs are not always in time order (the Intel log's scan timestamps step back four
  // times): match against the reference sorted by time.
  std::vector<TrackRow> ref = ref_in;
  std::stable_sort(ref.begin(), ref.end(),
                   [](const TrackRow& a, const TrackRow& b) { return a.stamp < b.stamp; });
  EvalResult r;
  r.rows = track.size();
  struct Err {
    core::TimePoint t;
    double pos, head;
  };
  std::vector<Err> errs;
  // A track of this very log (one row per scan, the scans' own stamps) is matched row by row:
  // the exact correspondence, and the only one when the log's stamps repeat (the CSAIL log
  // prints every time stamp as 1.13486e+09: all 406 scans carry the same second, and matching
  // by time paired every row with one reference pose).
  bool same_rows = track.size() == ref_in.size() && !track.empty();
  for (std::size_t i = 0; same_rows && i < track.size(); ++i)
    same_rows = track[i].stamp == ref_in[i].stamp;
  if (same_rows) {
    for (std::size_t i = 0; i < track.size(); ++i) {
      const TrackRow &row = track[i], &best = ref_in[i];
      errs.push_back({row.stamp, std::hypot(row.pose.x - best.pose.x, row.pose.y - best.pose.y),
                      std::abs(core::angle_diff(row.pose.theta, best.pose.theta))});
    }
  }
  for (const auto& row : track) {
    if (same_rows) break;
    auto it = std::lower_bound(ref.begin(), ref.end(), row.stamp,
                               [](const TrackRow& a, core::TimePoint t) { return a.stamp < t; });
    const TrackRow* best = nullptr;
    if (it != ref.end()) best = &*it;
    if (it != ref.begin() && (!best || row.stamp - (it - 1)->stamp < best->stamp - row.stamp))
      best = &*(it - 1);
    if (!best || std::chrono::abs(best->stamp - row.stamp) > o.max_dt) continue;
    errs.push_back({row.stamp, std::hypot(row.pose.x - best->pose.x, row.pose.y - best->pose.y),
                    std::abs(core::angle_diff(row.pose.theta, best->pose.theta))});
  }
  r.matched = errs.size();
  r.skip_fraction = o.skip_fraction;
  r.skipped = std::size_t(std::floor(o.skip_fraction * double(errs.size())));
  if (r.skipped < errs.size()) {
    double sp = 0, sh = 0;
    for (std::size_t i = r.skipped; i < errs.size(); ++i) {
      sp += errs[i].pos * errs[i].pos;
      sh += errs[i].head * errs[i].head;
    }
    r.evaluated_after_skip = errs.size() - r.skipped;
    r.position_rmse_after_skip_m = std::sqrt(sp / double(r.evaluated_after_skip));
    r.heading_rmse_after_skip_rad = std::sqrt(sh / double(r.evaluated_after_skip));
  }
  std::size_t start = errs.size();
  for (std::size_t i = 0; i + std::size_t(o.converged_hold) <= errs.size(); ++i) {
    bool ok = true;
    for (std::size_t k = i; k < i + std::size_t(o.converged_hold) && ok; ++k)
      ok = errs[k].pos < o.converged_position_m && errs[k].head < o.converged_heading_rad;
    if (ok) {
      start = i;
      break;
    }
  }
  if (start == errs.size()) return r;
  r.converged = true;
  r.rows_to_converge = start;
  r.time_to_converge = errs[start].t - errs.front().t;
  double sp = 0, sh = 0;
  for (std::size_t i = start; i < errs.size(); ++i) {
    sp += errs[i].pos * errs[i].pos;
    sh += errs[i].head * errs[i].head;
    r.max_position_error_m = std::max(r.max_position_error_m, errs[i].pos);
    r.max_heading_error_rad = std::max(r.max_heading_error_rad, errs[i].head);
    if (errs[i].pos > o.lost_position_m) {
      ++r.rows_lost;
      if (i + 1 < errs.size()) r.time_lost += errs[i + 1].t - errs[i].t;
    }
  }
  r.evaluated = errs.size() - start;
  r.position_rmse_m = std::sqrt(sp / double(r.evaluated));
  r.heading_rmse_rad = std::sqrt(sh / double(r.evaluated));
  return r;
}

namespace {

// The RMSE after the first 10 % of the rows: the figure the goals and the MRPT peer's
// README use. Printed even when the run never converged (it is then large, not absent).
void print_after_skip(std::ostream& out, const EvalResult& r) {
  constexpr double kDeg = 180.0 / 3.14159265358979323846;
  char label[64], buf[384];
  std::snprintf(label, sizeof label, "after_first_%gpct", r.skip_fraction * 100.0);
  if (r.evaluated_after_skip == 0) {
    std::snprintf(buf, sizeof buf,
                  "%s_rows: 0\n%s_position_rmse_m: n/a\n%s_heading_rmse_deg: n/a\n", label, label,
                  label);
  } else {
    std::snprintf(buf, sizeof buf,
                  "%s_rows: %zu\n%s_position_rmse_m: %.4f\n%s_heading_rmse_deg: %.3f\n", label,
                  r.evaluated_after_skip, label, r.position_rmse_after_skip_m, label,
                  r.heading_rmse_after_skip_rad * kDeg);
  }
  out << buf;
}

}  // namespace

void print_eval(std::ostream& out, const EvalResult& r) {
  constexpr double kDeg = 180.0 / 3.14159265358979323846;
  char buf[512];
  std::snprintf(buf, sizeof buf, "rows: %zu\nmatched: %zu\nconverged: %s\n", r.rows, r.matched,
                r.converged ? "yes" : "no");
  out << buf;
  if (r.evaluated == 0) {
    // Nothing to score: a run that never converged has no error figures, and zeros here would
    // read as a perfect run (issue 14).
    out << "scans_to_converge: n/a\ntime_to_converge_s: n/a\nevaluated: 0\n"
           "position_rmse_m: n/a\nheading_rmse_deg: n/a\nmax_position_error_m: n/a\n"
           "max_heading_error_deg: n/a\ntime_lost_s: n/a\nrows_lost: n/a\n";
    print_after_skip(out, r);
    return;
  }
  std::snprintf(buf, sizeof buf,
                "scans_to_converge: %zu\n"
                "time_to_converge_s: %.3f\nevaluated: %zu\nposition_rmse_m: %.4f\n"
                "heading_rmse_deg: %.3f\nmax_position_error_m: %.4f\nmax_heading_error_deg: %.3f\n"
                "time_lost_s: %.3f\nrows_lost: %zu\n",
                r.rows_to_converge, core::to_seconds(r.time_to_converge), r.evaluated,
                r.position_rmse_m, r.heading_rmse_rad * kDeg, r.max_position_error_m,
                r.max_heading_error_rad * kDeg, core::to_seconds(r.time_lost), r.rows_lost);
  out << buf;
  print_after_skip(out, r);
}

}  // namespace floorcast::logs
