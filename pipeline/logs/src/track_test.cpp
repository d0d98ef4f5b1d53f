#include "floorcast/logs/track.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <sstream>

#include "floorcast/core/error.hpp"

namespace floorcast::logs {
namespace {

TEST(Track, RoundTripsAndRefusesBadRows) {
  const std::vector<TrackRow> rows = {{core::time_at(0.5), {1, 2, 0.25}},
                                      {core::time_at(1.5), {-1, 2.125, -3}}};
  std::ostringstream out;
  write_track(out, rows);
  EXPECT_EQ(out.str().substr(0, 12), "t,x,y,theta\n");
  std::istringstream in(out.str());
  const auto back = read_track(in, "t.csv");
  ASSERT_EQ(back.size(), 2u);
  EXPECT_DOUBLE_EQ(back[1].pose.y, 2.125);
  EXPECT_EQ(back[1].stamp, core::time_at(1.5));
  auto bad = [](const std::string& text) {
    std::istringstream s(text);
    EXPECT_THROW(read_track(s, "b.csv"), core::Error) << text;
  };
  bad("");
  bad("x,y\n");
  bad("t,x,y,theta\n1,2,3\n");
  bad("t,x,y,theta\n1,2,3,4,5\n");
  bad("t,x,y,theta\n1,nan,0,0\n");
}

// The optional columns (replay --covariance): written with their header, read back with the
// health, and the short form still read as before (eval reads both).
TEST(Track, TheLongFormCarriesCovarianceAndLost) {
  std::vector<TrackRow> rows = {
      {core::time_at(0.5), {1, 2, 0.25}, TrackHealth{1e-6, -2e-7, 4e-6, 3e-5, 0.125}},
      {core::time_at(1.5), {-1, 2.125, -3}, std::nullopt}};
  std::ostringstream out;
  write_track(out, rows, TrackColumns::WithHealth);
  EXPECT_EQ(out.str(),
            "t,x,y,theta,cov_xx,cov_xy,cov_yy,cov_thth,lost\n"
            "0.500000,1.000000,2.000000,0.250000,1e-06,-2e-07,4e-06,3e-05,0.125000\n"
            "1.500000,-1.000000,2.125000,-3.000000,0,0,0,0,0.000000\n");
  std::istringstream in(out.str());
  const auto back = read_track(in, "t.csv");
  ASSERT_EQ(back.size(), 2u);
  ASSERT_TRUE(back[0].health);
  EXPECT_DOUBLE_EQ(back[0].health->cov_xy, -2e-7);
  EXPECT_DOUBLE_EQ(back[0].health->lost, 0.125);
  EXPECT_DOUBLE_EQ(back[1].pose.theta, -3.0);
  // The default stays the short form, whatever the rows carry.
  std::ostringstream short_form;
  write_track(short_form, rows);
  EXPECT_EQ(short_form.str().substr(0, 12), "t,x,y,theta\n");
  std::istringstream s2(short_form.str());
  EXPECT_FALSE(read_track(s2, "s.csv")[0].health);
  auto bad = [](const std::string& text) {
    std::istringstream s(text);
    EXPECT_THROW(read_track(s, "b.csv"), core::Error) << text;
  };
  const std::string h = "t,x,y,theta,cov_xx,cov_xy,cov_yy,cov_thth,lost\n";
  bad(h + "1,2,3,4\n");                     // a short row under the long header
  bad(h + "1,2,3,4,0,0,0,0,0,9\n");         // one too many
  bad(h + "1,2,3,4,-1,0,0,0,0\n");          // a negative variance
  bad(h + "1,2,3,4,0,0,0,0,1.5\n");         // lost beyond 1
  bad("t,x,y,theta\n1,2,3,4,0,0,0,0,0\n");  // a long row under the short header
}

TEST(Track, AcceptsAByteOrderMarkAndRefusesStampsBeyondTheClock) {
  std::istringstream bom("\xEF\xBB\xBFt,x,y,theta\r\n1,2,3,0.5\r\n");
  const auto rows = read_track(bom, "bom.csv");
  ASSERT_EQ(rows.size(), 1u);
  EXPECT_DOUBLE_EQ(rows[0].pose.y, 3.0);
  std::istringstream far("t,x,y,theta\n1e300,0,0,0\n");
  try {
    read_track(far, "far.csv");
    ADD_FAILURE() << "accepted";
  } catch (const core::Error& e) {
    EXPECT_NE(std::string(e.what()).find("far.csv:2: t: 1e+300 s is outside the plausible time "
                                         "stamp range"),
              std::string::npos)
        << e.what();
  }
}

// Options that matched nothing (a negative or NaN window) or anything (a hold of 0) scored a
// run as perfect; they are refused with their range.
TEST(Track, EvalOptionsOutOfRangeAreRefused) {
  const std::vector<TrackRow> rows = {{core::time_at(0.5), {1, 2, 0.25}}};
  auto error_of = [&](const EvalOptions& o) {
    try {
      evaluate_track(rows, rows, o);
    } catch (const core::Error& e) {
      return std::string(e.what());
    }
    return std::string("evaluated");
  };
  EXPECT_EQ(error_of({}), "evaluated");
  EvalOptions o;
  o.max_dt = -std::chrono::seconds(1);
  EXPECT_EQ(error_of(o),
            "eval: --max-dt: -1 s is outside the plausible time window range 0 .. 86400 s");
  o = {};
  o.converged_hold = 0;
  EXPECT_NE(error_of(o).find("eval: --converged-hold: 0 is outside"), std::string::npos);
  o = {};
  o.converged_position_m = std::nan("");
  EXPECT_NE(error_of(o).find("eval: --converged-position: nan is not a finite"), std::string::npos)
      << error_of(o);
  o = {};
  o.converged_heading_rad = 0;
  EXPECT_NE(error_of(o).find("eval: --converged-heading: 0 deg"), std::string::npos);
  o = {};
  o.lost_position_m = -1;
  EXPECT_NE(error_of(o).find("eval: --lost-position: -1 m"), std::string::npos);
}

TEST(Track, EvaluatesConvergenceRmseAndLostTime) {
  std::vector<TrackRow> ref, track;
  for (int i = 0; i < 100; ++i) {
    ref.push_back({core::time_at(double(i)), {double(i) * 0.1, 0, 0}});
    double ex = 0.0, eth = 0.0;
    if (i < 10)
      ex = 3.0;  // before convergence: far off
    else if (i >= 50 && i < 53)
      ex = 2.0;  // briefly lost
    else
      ex = (i % 2 ? 0.05 : -0.05), eth = 0.01;
    track.push_back({core::time_at(double(i) + 0.01), {double(i) * 0.1 + ex, 0, eth}});
  }
  const EvalResult r = evaluate_track(track, ref);
  EXPECT_EQ(r.rows, 100u);
  EXPECT_EQ(r.matched, 100u);
  EXPECT_TRUE(r.converged);
  EXPECT_EQ(r.rows_to_converge, 10u);
  EXPECT_NEAR(core::to_seconds(r.time_to_converge), 10.0, 1e-9);
  EXPECT_EQ(r.evaluated, 90u);
  EXPECT_NEAR(r.position_rmse_m, std::sqrt((87 * 0.0025 + 3 * 4.0) / 90), 1e-9);
  EXPECT_NEAR(r.max_position_error_m, 2.0, 1e-9);
  EXPECT_EQ(r.rows_lost, 3u);
  EXPECT_NEAR(core::to_seconds(r.time_lost), 3.0, 1e-9);
  EXPECT_NEAR(r.heading_rmse_rad, std::sqrt(87 * 1e-4 / 90), 1e-9);
  // After the first 10 % of the rows (here exactly the unconverged ones), whatever convergence.
  EXPECT_EQ(r.skipped, 10u);
  EXPECT_EQ(r.evaluated_after_skip, 90u);
  EXPECT_NEAR(r.position_rmse_after_skip_m, r.position_rmse_m, 1e-12);
  // With 20 % skipped, the lost rows 50..52 still count, the unconverged ones do not.
  EvalOptions o20;
  o20.skip_fraction = 0.2;
  const EvalResult r20 = evaluate_track(track, ref, o20);
  EXPECT_EQ(r20.evaluated_after_skip, 80u);
  EXPECT_NEAR(r20.position_rmse_after_skip_m, std::sqrt((77 * 0.0025 + 3 * 4.0) / 80), 1e-9);
  // A run that converges late is charged for it: the rows 10..19 far off count after 10 %.
  std::vector<TrackRow> late = track;
  for (int i = 10; i < 20; ++i) late[std::size_t(i)].pose.x += 3.0;
  const EvalResult rl = evaluate_track(late, ref);
  EXPECT_GT(rl.position_rmse_after_skip_m, 0.9);
  EXPECT_LT(rl.position_rmse_m, 0.4);
  o20.skip_fraction = 1.0;
  EXPECT_THROW(evaluate_track(track, ref, o20), core::Error);
  // Nothing within max_dt: nothing matched, not converged.
  for (auto& t : track) t.stamp += core::seconds(10.5);
  const EvalResult none = evaluate_track(track, ref);
  EXPECT_FALSE(none.converged);
  EXPECT_EQ(none.matched, 0u);
}

// A log whose stamps repeat (CSAIL: every scan stamped 1.13486e+09): the track of that log, one
// row per scan with the scans' own stamps, is matched row by row.
TEST(Track, ATrackOfTheLogWithRepeatedStampsIsMatchedRowByRow) {
  std::vector<TrackRow> ref, track;
  for (int i = 0; i < 50; ++i) {
    ref.push_back({core::time_at(1134860000.0), {double(i), 2.0 * i, 0.01 * i}});
    track.push_back({core::time_at(1134860000.0), {double(i) + 0.03, 2.0 * i, 0.01 * i}});
  }
  const EvalResult r = evaluate_track(track, ref);
  EXPECT_EQ(r.matched, 50u);
  ASSERT_TRUE(r.converged);
  EXPECT_EQ(r.rows_to_converge, 0u);
  EXPECT_NEAR(r.position_rmse_m, 0.03, 1e-9);
  EXPECT_NEAR(r.heading_rmse_rad, 0.0, 1e-12);
}

}  // namespace
}  // namespace floorcast::logs
