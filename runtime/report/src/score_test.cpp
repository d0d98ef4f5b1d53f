#include "floorcast/report/score.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <random>

#include "floorcast/core/error.hpp"
#include "floorcast/testing/testing.hpp"

namespace floorcast::report {
namespace {

constexpr double kPi = std::numbers::pi;

// --- The reference: brute force over every truth row, formulas written out -----------------

struct RefResult {
  std::size_t matched = 0, module_errors = 0, outside = 0;
  double rmse_m = 0, rmse_deg = 0, max_m = 0;
};

RefResult reference(const std::vector<PoseRow>& truth, const std::vector<PoseRow>& estimate,
                    double max_gap) {
  RefResult r;
  double sp = 0, sh = 0;
  for (const auto& e : estimate) {
    if (!e.has_pose) continue;
    // The latest truth row at or before t, the earliest at or after it: a linear scan.
    const PoseRow *before = nullptr, *after = nullptr;
    for (const auto& q : truth) {
      if (q.t_s <= e.t_s && (!before || q.t_s >= before->t_s)) before = &q;
      if (q.t_s >= e.t_s && (!after || q.t_s < after->t_s)) after = &q;
    }
    if (!before || !after || after->t_s - before->t_s > max_gap) {
      ++r.outside;
      continue;
    }
    double x, y, th;
    const bool in_b = before->module == e.module, in_a = after->module == e.module;
    if (before->t_s == after->t_s || (in_b && !in_a) || (in_a && !in_b)) {
      const PoseRow* q = before->t_s == after->t_s ? before : in_b ? before : after;
      if (q->module != e.module) {
        ++r.module_errors;
        continue;
      }
      x = q->pose.x, y = q->pose.y, th = q->pose.theta;
    } else if (in_b && in_a) {
      const double s = (e.t_s - before->t_s) / (after->t_s - before->t_s);
      x = (1 - s) * before->pose.x + s * after->pose.x;
      y = (1 - s) * before->pose.y + s * after->pose.y;
      const double d = std::atan2(std::sin(after->pose.theta - before->pose.theta),
                                  std::cos(after->pose.theta - before->pose.theta));
      th = before->pose.theta + s * d;
    } else {
      ++r.module_errors;
      continue;
    }
    ++r.matched;
    const double ep = std::sqrt((e.pose.x - x) * (e.pose.x - x) + (e.pose.y - y) * (e.pose.y - y));
    const double eh =
        std::abs(std::atan2(std::sin(e.pose.theta - th), std::cos(e.pose.theta - th)));
    sp += ep * ep;
    sh += eh * eh;
    r.max_m = std::max(r.max_m, ep);
  }
  r.rmse_m = std::sqrt(sp / double(r.matched));
  r.rmse_deg = std::sqrt(sh / double(r.matched)) * 180.0 / kPi;
  return r;
}

// A robot driving a curve in module 0 for 6 s, through a door into module 1 (frame shifted by
// 10 m), truth every 50 ms; the heading turns through +-pi on the way.
std::vector<PoseRow> make_truth() {
  std::vector<PoseRow> t;
  for (int i = 0; i <= 240; ++i) {
    const double s = i * 0.05;
    PoseRow r;
    r.t_s = s + 0.013;
    r.module = s < 6.0 ? 0 : 1;
    r.pose = {1 + 0.3 * s - (r.module ? 10.0 : 0.0), 2 + std::sin(0.5 * s),
              core::wrap_angle(2.5 + 0.4 * s)};
    t.push_back(r);
  }
  return t;
}

// Cycles at irregular times, noisy poses, the module switched 0.25 s late at the door, no
// estimate for the first rows, a few rows past the truth's end.
std::vector<PoseRow> make_estimate(const std::vector<PoseRow>& truth, std::uint64_t seed) {
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> dt(0.06, 0.14), noise(-0.05, 0.05);
  std::vector<PoseRow> est;
  for (double t = 0.0; t < 12.4; t += dt(rng)) {
    PoseRow e;
    e.t_s = t;
    e.module = t < 6.25 ? 0 : 1;
    e.has_pose = t > 0.3;
    const auto near = resample_truth(truth, std::clamp(t, 0.02, 12.0), e.module, 1.0);
    e.pose = {near.pose.x + noise(rng), near.pose.y + noise(rng),
              core::wrap_angle(near.pose.theta + noise(rng))};
    est.push_back(e);
  }
  return est;
}

TEST(Score, MatchesTheBruteForceReference) {
  const auto truth = make_truth();
  for (std::uint64_t seed : {1u, 2u, 3u}) {
    ScoreInputs in;
    in.truth = truth;
    in.estimate = make_estimate(truth, seed);
    const Score s = score_run(in);
    const RefResult r = reference(in.truth, in.estimate, 1.0);
    EXPECT_EQ(s.matched, r.matched);
    EXPECT_EQ(s.module_errors, r.module_errors);
    EXPECT_EQ(s.outside_truth, r.outside);
    EXPECT_GT(s.module_errors, 0u);  // the late switch at the door is counted, not dropped
    EXPECT_GT(s.outside_truth, 0u);  // before the first truth row, after the last
    EXPECT_EQ(s.rows, in.estimate.size());
    EXPECT_EQ(s.rows - s.estimated + s.matched + s.module_errors + s.outside_truth, s.rows);
    ASSERT_TRUE(s.converged);
    // Tolerance: the two compute the same quantities by different formulas (lerp vs weighted
    // sum, wrap_angle vs atan2); double rounding stays below 1e-9.
    EXPECT_NEAR(*s.rmse_m, r.rmse_m, 1e-9);
    EXPECT_NEAR(*s.rmse_deg, r.rmse_deg, 1e-9);
    EXPECT_NEAR(*s.max_error_m, r.max_m, 1e-9);
    // Uniform noise of +-5 cm per axis: RMSE sqrt(2 * 0.05^2 / 3) = 4.1 cm.
    EXPECT_NEAR(*s.rmse_m, 0.0408, 0.006);
    EXPECT_EQ(s.modules, (std::vector<int>{0, 1}));
  }
}

TEST(Score, ResamplesLinearlyAndTheHeadingOnTheShorterArc) {
  std::vector<PoseRow> truth{{0.0, 2, true, {0, 0, 3.0}},
                             {1.0, 2, true, {1, 2, -3.0}},
                             {2.0, 3, true, {5, 5, 0}},
                             {5.0, 3, true, {6, 6, 0}}};
  auto r = resample_truth(truth, 0.5, 2, 1.0);
  ASSERT_EQ(r.kind, Resampled::Kind::matched);
  EXPECT_NEAR(r.pose.x, 0.5, 1e-12);
  EXPECT_NEAR(r.pose.y, 1.0, 1e-12);
  EXPECT_NEAR(std::abs(r.pose.theta), kPi, 1e-12);  // through pi, not through 0
  r = resample_truth(truth, 0.25, 2, 1.0);
  EXPECT_NEAR(r.pose.theta, 3.0 + 0.25 * (2 * kPi - 6.0), 1e-12);
  // Between a row of module 2 and one of module 3: the row in the asked module.
  r = resample_truth(truth, 1.5, 3, 1.0);
  ASSERT_EQ(r.kind, Resampled::Kind::matched);
  EXPECT_EQ(r.pose.x, 5);
  EXPECT_EQ(resample_truth(truth, 1.5, 7, 1.0).kind, Resampled::Kind::module_error);
  EXPECT_EQ(resample_truth(truth, 0.5, 3, 1.0).kind, Resampled::Kind::module_error);
  EXPECT_EQ(resample_truth(truth, 3.0, 3, 1.0).kind, Resampled::Kind::outside);  // a 3 s gap
  EXPECT_EQ(resample_truth(truth, 3.0, 3, 5.0).kind, Resampled::Kind::matched);
  EXPECT_EQ(resample_truth(truth, -0.1, 2, 1.0).kind, Resampled::Kind::outside);
  EXPECT_EQ(resample_truth(truth, 5.1, 3, 1.0).kind, Resampled::Kind::outside);
  r = resample_truth(truth, 5.0, 3, 1.0);  // exactly on the last row
  ASSERT_EQ(r.kind, Resampled::Kind::matched);
  EXPECT_EQ(r.pose.x, 6);
}

TEST(Score, ARunThatNeverLocalizedIsNotReportedAsGood) {
  const auto truth = make_truth();
  ScoreInputs in;
  in.truth = truth;
  // An empty estimate.
  Score s = score_run(in);
  EXPECT_FALSE(s.converged);
  EXPECT_FALSE(s.rmse_m);
  EXPECT_FALSE(s.max_error_m);
  EXPECT_NE(summary_json(s).find("\"rmse_m\": null"), std::string::npos);
  // Rows but never a pose.
  in.estimate = make_estimate(truth, 4);
  for (auto& e : in.estimate) e.has_pose = false;
  s = score_run(in);
  EXPECT_FALSE(s.converged);
  EXPECT_FALSE(s.rmse_m);
  EXPECT_EQ(s.estimated, 0u);
  // A pose on only 30 % of the rows, each one perfect: still not converged.
  in.estimate = make_estimate(truth, 5);
  for (std::size_t i = 0; i < in.estimate.size(); ++i) {
    auto& e = in.estimate[i];
    e.has_pose = i % 10 < 3 && e.t_s > 0.1 && e.t_s < 5.9;
    e.pose = resample_truth(truth, e.t_s, e.module, 1.0).pose;
  }
  s = score_run(in);
  EXPECT_GT(s.matched, 0u);
  EXPECT_EQ(*s.median_error_m, 0.0);
  EXPECT_FALSE(s.converged);
  EXPECT_FALSE(s.rmse_m);
  // Poses on every row, but 3 m off: localized somewhere else.
  in.estimate = make_estimate(truth, 6);
  for (auto& e : in.estimate) e.pose.x += 3.0;
  s = score_run(in);
  EXPECT_FALSE(s.converged);
  EXPECT_NEAR(*s.median_error_m, 3.0, 0.1);
}

TEST(Score, ArrivalDurationDistanceLostBumpsAndCycles) {
  ScoreInputs in;
  for (int i = 0; i <= 100; ++i)  // 1 m/s along x for 10 s, module 0
    in.truth.push_back({0.1 * i, 0, true, {0.1 * i, 1.0, 0.0}});
  for (int i = 0; i <= 100; ++i) in.estimate.push_back({0.1 * i, 0, true, {0.1 * i, 1.0, 0.0}});
  Score s = score_run(in);
  EXPECT_FALSE(s.arrived);  // no events file: not arrived
  EXPECT_FALSE(s.bumps);
  EXPECT_FALSE(s.cycle_p99_ms);
  ASSERT_TRUE(s.duration_s);
  EXPECT_NEAR(*s.duration_s, 10.0, 1e-9);
  EXPECT_NEAR(s.distance_m, 10.0, 1e-9);
  EXPECT_TRUE(s.converged);
  EXPECT_NEAR(*s.rmse_m, 0.0, 1e-12);

  in.events = std::vector<EventRow>{{2.0, "start", ""},
                                    {4.0, "lost", "0.7"},
                                    {4.5, "relocalized", ""},
                                    {6.0, "lost", "0.8"},
                                    {8.0, "arrived", "0:8,1"}};
  in.sim_events = std::vector<EventRow>{
      {3.0, "bump", "0 3.0 1.2"}, {5.0, "door", "1"}, {7.0, "bump", "0 7.0 1.2"}};
  in.telemetry = std::vector<TelemetryRow>{};
  for (int i = 1; i <= 100; ++i) {
    TelemetryRow r;
    r.t_s = 0.1 * i;
    r.ms[kStages - 1] = i;  // total 1..100 ms
    in.telemetry->push_back(r);
  }
  s = score_run(in);
  EXPECT_TRUE(s.arrived);
  EXPECT_NEAR(*s.duration_s, 6.0, 1e-9);
  EXPECT_NEAR(s.distance_m, 6.0, 1e-9);
  EXPECT_EQ(s.lost_events, 2u);
  EXPECT_EQ(s.bumps, 2u);
  EXPECT_EQ(s.cycle_p50_ms, 50.0);
  EXPECT_EQ(s.cycle_p99_ms, 99.0);
  const std::string j = summary_json(s);
  for (const char* key : {"\"arrived\": true", "\"duration_s\": 6.000", "\"distance_m\": 6.000",
                          "\"rmse_m\": 0.0000", "\"rmse_deg\": 0.000", "\"max_error_m\": 0.0000",
                          "\"lost_events\": 2", "\"bumps\": 2", "\"cycle_p50_ms\": 50.000",
                          "\"cycle_p99_ms\": 99.000", "\"converged\": true", "\"modules\": [0]"})
    EXPECT_NE(j.find(key), std::string::npos) << key << "\n" << j;
  std::ostringstream table;
  print_score(table, s);
  EXPECT_NE(table.str().find("arrived          yes"), std::string::npos) << table.str();
}

// A kidnap at 5 s carries the truth 4 m; the estimate follows the old track until 6 s, is
// absent while relocalizing, and is right again from 7.2 s. Recovery: 2.2 s and the scans the
// telemetry saw from 5 to 7.2 s; the loss at 5.5 s is the kidnap's, the one at 9 s is not.
TEST(Score, AKidnapsRecoveryIsTimedInSecondsAndScans) {
  ScoreInputs in;
  const auto truth_x = [](double t) { return t < 5.0 ? 0.1 * t : 0.1 * t + 4.0; };
  for (int i = 0; i <= 150; ++i)
    in.truth.push_back({0.1 * i, 0, true, {truth_x(0.1 * i), 1.0, 0.0}});
  for (int i = 0; i <= 150; ++i) {
    const double t = 0.1 * i;
    if (t > 6.05 && t < 7.15) {
      in.estimate.push_back({t, 0, false, {}});  // relocalizing: no pose
      continue;
    }
    const double x = t < 6.05 ? 0.1 * t : truth_x(t) + 0.05;
    in.estimate.push_back({t, 0, true, {x, 1.0, 0.0}});
    // Between the truth's last row before the kidnap and its first after: scored against a
    // truth interpolated across the 4 m jump (2 m off), so it belongs to the kidnap.
    if (i == 49) in.estimate.push_back({4.95, 0, true, {0.495, 1.0, 0.0}});
  }
  in.sim_events = std::vector<EventRow>{{5.0, "kidnap", "0 4.5 1 0"}};
  in.events = std::vector<EventRow>{{5.5, "lost", ""}, {7.2, "relocalized", ""}, {9.0, "lost", ""}};
  in.telemetry = std::vector<TelemetryRow>{};
  for (int i = 0; i <= 150; ++i) {
    TelemetryRow r;
    r.t_s = 0.1 * i;
    r.scan = i % 2 == 0;  // a scan every other cycle
    in.telemetry->push_back(r);
  }
  Score s = score_run(in);
  EXPECT_EQ(s.kidnaps, 1u);
  ASSERT_TRUE(s.kidnap_recovery_s);
  EXPECT_NEAR(*s.kidnap_recovery_s, 2.2, 1e-9);
  ASSERT_TRUE(s.kidnap_recovery_scans);
  EXPECT_EQ(*s.kidnap_recovery_scans, 11u);  // cycles 5.2, 5.4, ..., 7.2 s
  EXPECT_EQ(s.lost_events, 2u);
  EXPECT_EQ(s.lost_events_unexplained, 1u);
  // Outside the kidnap's 5.0-7.2 s: exact before it, 5 cm off after it.
  ASSERT_TRUE(s.tracked_rmse_m && s.rmse_m);
  std::size_t before = 0, after = 0;
  for (const auto& e : in.estimate) {
    before += e.has_pose && e.t_s < 4.9 - 1e-9;  // the truth's last row before: 4.9 s
    after += e.has_pose && e.t_s > 7.2 + 1e-9;
  }
  EXPECT_NEAR(*s.tracked_rmse_m, std::sqrt(0.05 * 0.05 * double(after) / double(before + after)),
              1e-9);
  EXPECT_NEAR(*s.tracked_max_error_m, 0.05, 1e-9);
  EXPECT_GT(*s.max_error_m, 3.9);  // the rows on the old track count in the whole run's
  const std::string j = summary_json(s);
  for (const char* key : {"\"kidnaps\": 1", "\"kidnap_recovery_s\": 2.200",
                          "\"kidnap_recovery_scans\": 11", "\"lost_events_unexplained\": 1"})
    EXPECT_NE(j.find(key), std::string::npos) << key << "\n" << j;

  // Never right again: not recovered, and every loss after the kidnap is its.
  for (auto& e : in.estimate)
    if (e.t_s > 6.05 && e.has_pose) e.pose.x += 3.0;
  s = score_run(in);
  EXPECT_EQ(s.kidnaps, 1u);
  EXPECT_FALSE(s.kidnap_recovery_s);
  EXPECT_FALSE(s.kidnap_recovery_scans);
  EXPECT_EQ(s.lost_events_unexplained, 0u);
  EXPECT_NE(summary_json(s).find("\"kidnap_recovery_s\": null"), std::string::npos);
  std::ostringstream table;
  print_score(table, s);
  EXPECT_NE(table.str().find("not recovered"), std::string::npos) << table.str();
}

TEST(Score, ReadersRefuseMalformedFilesNamingLineAndColumn) {
  testing::TempDir tmp;
  const auto p = tmp / "x.csv";
  const std::string f = p.string();
  auto error = [&](const std::string& text, auto reader) {
    testing::write_text(p, text);
    try {
      reader(p);
    } catch (const core::Error& e) {
      return std::string(e.what());
    }
    return std::string("(accepted)");
  };
  const std::string h = "t,module,x,y,theta\n";
  EXPECT_EQ(error(h + "0,0,1,2,0\n0.05,0,1,2x,0\n", read_truth),
            f + ":3:10: y: expected a number, got '2x'");
  EXPECT_EQ(error(h + "0,0,1,2,0\n0,0,1,2,0\n", read_truth),
            f + ":3:1: t: time 0 s is not after 0 s on the line before");
  EXPECT_EQ(error(h + "0,0,,,\n", read_truth), f + ":2:5: x: the truth has no pose on this line");
  EXPECT_EQ(error(h + "0,-1,,,\n0.1,2,1,2,3\n", read_estimate), "(accepted)");
  EXPECT_EQ(error(h + "0,0,1,,0\n", read_estimate), f + ":2:7: y: expected a number, got ''");
  EXPECT_EQ(error(h + "0,-1,1,2,0\n", read_estimate),
            f + ":2:3: module: a pose needs a module (got -1)");
  EXPECT_EQ(error("t,x,y,theta\n", read_estimate),
            f + ":1: header is 't,x,y,theta', expected 't,module,x,y,theta'");
  EXPECT_EQ(error("t,kind,detail\n1.5,Bump!,x\n", read_events),
            f + ":2:5: kind: expected an event kind (a-z and _), got 'Bump!'");
  testing::write_text(p, "t,kind,detail\n1.5,bump,0 1.0,2.0\n2,lift_arrived,3\n");
  const auto ev = read_events(p);
  ASSERT_EQ(ev.size(), 2u);
  EXPECT_EQ(ev[0].detail, "0 1.0,2.0");
  EXPECT_EQ(ev[1].kind, "lift_arrived");
}

TEST(Score, TrajectoryPlotDrawsTheGridAndBothTracksInTheModulesFrame) {
  // A 4 m x 2 m module at 5 cm, origin (10, 20): a wall along the top row.
  core::GridGeometry g(40, 80, 0.05, {10, 20});
  artifacts::OccupancyGrid grid(g, artifacts::Cell::Free);
  for (int c = 0; c < 80; ++c) grid.set({39, c}, artifacts::Cell::Occupied);
  std::vector<PoseRow> truth, est;
  for (int i = 0; i <= 30; ++i) {
    truth.push_back({0.1 * i, 4, true, {10.5 + 0.1 * i, 20.5, 0}});
    est.push_back({0.1 * i, 4, true, {10.5 + 0.1 * i, 21.0, 0}});
  }
  est.push_back({3.1, 5, true, {0, 0, 0}});  // another module's row: not drawn here
  const auto c = trajectory_plot(grid, 4, truth, est);
  const double ppm = c.width() / 4.0;
  EXPECT_EQ(c.width(), 1000);
  EXPECT_EQ(c.height(), 500 + kTrajectoryHeader);
  auto pixel = [&](double x, double y) {
    return c.at(int((x - 10) * ppm), int(c.height() - (y - 20) * ppm));
  };
  auto is = [](picture::Rgb a, picture::Rgb b) { return a.r == b.r && a.g == b.g && a.b == b.b; };
  EXPECT_TRUE(is(pixel(12.0, 20.5), picture::kGreen));
  EXPECT_TRUE(is(pixel(12.0, 21.0), picture::kRed));
  EXPECT_TRUE(is(pixel(12.0, 21.98), picture::kBlack));  // the wall row
  EXPECT_TRUE(is(pixel(12.0, 20.25), picture::kWhite));  // free
  testing::TempDir tmp;
  plot_trajectories(grid, 4, truth, est, tmp / "traj-04.png");
  EXPECT_EQ(testing::read_text(tmp / "traj-04.png").substr(1, 3), "PNG");
}

}  // namespace
}  // namespace floorcast::report
