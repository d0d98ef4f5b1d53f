// The run loop (Mission) on fakes: a world that integrates the commands exactly and casts its
// scans from a synthetic building of two rooms (mission_fixture.hpp). Every test asserts on
// the world's truth, not on the loop's own belief.
#include "floorcast/robot/mission.hpp"

#include <gtest/gtest.h>

#include <cstdio>
#include <numbers>
#include <thread>

#include "floorcast/logs/log.hpp"
#include "floorcast/replay/replay.hpp"
#include "floorcast/robot/run_csv.hpp"
#include "mission_fixture.hpp"

namespace floorcast::robot {
namespace {

using testing::Rig;
using testing::Site;

double distance(const core::Pose2& a, core::Vec2 b) { return std::hypot(a.x - b.x, a.y - b.y); }

// The test configuration with the particles a global localization needs (KLD, 500 .. 6000):
// the uniform cloud over a module must hold enough of them.
mcl::MclConfig global_mcl_config() {
  mcl::MclConfig mcl = testing::test_mcl_config();
  mcl.particles.kld = true;
  mcl.particles.min_count = 500;
  mcl.particles.max_count = 6000;
  return mcl;
}

Site& site() {
  static Site s;  // the tables take a second to cast: once per binary
  return s;
}

TEST(Mission, LocalizesAndDrivesToAGoalInOneModule) {
  Rig rig(site(), {1.0, 1.0, 0.0});
  rig.mission.start_at(0, {1.1, 0.95, 0.05});  // 11 cm and 3 degrees off
  // The goal as the console sends it: a request, taken at the next cycle.
  Request goal;
  goal.kind = Request::Kind::set_goal;
  goal.module = 0;
  goal.pose = {4.8, 1.2, 0};
  rig.board.request(goal);
  double worst = 0, lost = 0;
  const bool arrived = rig.run_until(
      [&] {
        lost = std::max(lost, rig.mission.lost());
        if (rig.mission.stats().cycles > 20) worst = std::max(worst, rig.error_m());
        return rig.mission.state() == RunState::arrived;
      },
      60);
  ASSERT_TRUE(arrived);
  std::printf(
      "lost value while tracking: at most %.3f; worst error %.3f m; beams through walls "
      "at most %.0f %%\n",
      lost, worst, 100 * rig.mission.stats().max_through_share);
  EXPECT_LT(rig.mission.stats().max_through_share, MissionConfig{}.through_share);
  EXPECT_EQ(rig.mission.stats().lost_events, 0u);
  EXPECT_LT(distance(rig.world.truth(), {4.8, 1.2}), 0.2);
  EXPECT_LT(worst, 0.15) << "the estimate strayed from the truth while driving";
  EXPECT_EQ(rig.events.count("start"), 1);
  EXPECT_EQ(rig.events.count("progress"), 3);
  EXPECT_EQ(rig.events.count("arrived"), 1);
  EXPECT_TRUE(rig.cues.heard(Cue::start));
  EXPECT_TRUE(rig.cues.heard(Cue::progress_50));
  EXPECT_TRUE(rig.cues.heard(Cue::arrived));
  // Scans at 5 Hz, cycles at 10 Hz: about every other cycle ran on odometry alone.
  const auto& st = rig.mission.stats();
  EXPECT_EQ(std::uint64_t(rig.telemetry.cycles), st.cycles);
  EXPECT_GT(st.no_scan_cycles, st.cycles / 3);
  EXPECT_GT(st.scans, st.cycles / 3);
  EXPECT_GT(st.updates, 10u);
  EXPECT_TRUE(rig.world.commands.back().is_stop());
  // The board was published with the state and the route.
  const Status s = rig.board.latest();
  EXPECT_GT(s.sequence, 5u);
  EXPECT_EQ(s.module, 0);
  EXPECT_FALSE(s.particles.empty());
}

TEST(Mission, GoesRoundAnUnmappedObstacleOnItsRoute) {
  // A cup open towards the robot across its route, in the world only (the tables and the mesh
  // were made without it): the follower runs into it and makes no progress,
  // reports the blockage, and the loop plans a detour round what the scan shows
  // (nav::plan_detour), then arrives. Measured on the truth.
  struct BoxedSite : Site {
    BoxedSite() {
      world.box(7, 30, 15, 30);   // x [3.0, 3.1), y [0.7, 1.6)
      world.box(15, 27, 15, 30);  // the cup's rims: x [2.7, 3.1), y [1.5, 1.6)
      world.box(7, 27, 7, 30);    // ... and y [0.7, 0.8)
    }
  };
  static BoxedSite boxed;
  // In this 6 x 4 m room the cup hides half the view from inside it, which the filter's lost
  // value reads as a kidnap (0.27 > 0.2); that path has its own test: here the threshold is
  // out of reach, so the test sees the detour alone.
  MissionConfig config;
  config.lost_threshold = 0.95;
  Rig rig(boxed, {1.0, 1.0, 0.0}, config);
  rig.mission.start_at(0, {1.0, 1.0, 0.0});
  rig.mission.set_goal({0, {4.8, 1.2}});
  double closest = 1e9;  // the truth's centre to the box
  double worst = 0;      // the estimate's error
  const bool arrived = rig.run_until(
      [&] {
        const core::Pose2& t = rig.world.truth();
        auto to_rect = [&](double x0, double x1, double y0, double y1) {
          return std::hypot(std::max({x0 - t.x, 0.0, t.x - x1}),
                            std::max({y0 - t.y, 0.0, t.y - y1}));
        };
        closest = std::min({closest, to_rect(3.0, 3.1, 0.7, 1.6), to_rect(2.7, 3.1, 1.5, 1.6),
                            to_rect(2.7, 3.1, 0.7, 0.8)});
        worst = std::max(worst, rig.error_m());
        return rig.mission.state() == RunState::arrived;
      },
      120);
  if (!arrived)
    for (const auto& e : rig.events.events)
      std::printf("%.1f %s %s\n", e.t, e.kind.c_str(), e.detail.c_str());
  ASSERT_TRUE(arrived) << "truth " << rig.world.truth().x << ", " << rig.world.truth().y;
  EXPECT_LT(distance(rig.world.truth(), {4.8, 1.2}), 0.2);
  EXPECT_GE(rig.events.count("blocked"), 1);
  EXPECT_GE(rig.events.count("detour") + rig.events.count("replanned"), 1);
  EXPECT_GE(rig.mission.stats().replans, 1u);
  EXPECT_GT(closest, 0.17) << "the base touched the box";
  EXPECT_LT(worst, 0.25) << "the estimate strayed from the truth";
  std::printf("went round the box: %d blockage(s), closest centre-to-box %.3f m\n",
              rig.events.count("blocked"), closest);
}

TEST(Mission, CarriesTheCloudAcrossADoor) {
  Rig rig(site(), {1.0, 2.0, 0.0});
  rig.mission.start_at(0, {1.0, 2.0, 0.0});
  rig.mission.set_goal({1, {4.0, 2.6}});  // building (9.5, 2.6)
  // The plan opened module 1 in the background (a table and its filter: ~0.3 s of processor
  // time). The robot needs 15 s to reach the door; on a FakeClock that is a fraction of a
  // second, so wait for it here, as the robot's drive does.
  ASSERT_TRUE(rig.tables.prepared(1));
  while (!rig.tables.ready(1)) std::this_thread::sleep_for(std::chrono::milliseconds(5));
  double worst = 0;
  const bool arrived = rig.run_until(
      [&] {
        if (rig.mission.stats().cycles > 10) worst = std::max(worst, rig.error_m());
        return rig.mission.state() == RunState::arrived;
      },
      90);
  if (!arrived)
    for (const auto& e : rig.events.events)
      std::printf("%.1f %s %s\n", e.t, e.kind.c_str(), e.detail.c_str());
  ASSERT_TRUE(arrived);
  EXPECT_EQ(rig.mission.module(), 1);
  EXPECT_EQ(rig.mission.stats().portals, 1u);
  EXPECT_EQ(rig.events.count("portal"), 1);
  EXPECT_LT(distance(rig.world.truth(), {9.5, 2.6}), 0.2);
  EXPECT_LT(worst, 0.2);
  // The target is 5 ms (module_switch_bench: 0.3 ms for 500 particles on the campus); this is
  // wall time under a parallel ctest on two shared cores, hence the margin.
  EXPECT_LT(rig.mission.stats().last_switch_ms, 25.0);
  // Module 0 is unmapped (in the background), nothing after module 1 is mapped.
  const auto give_up = std::chrono::steady_clock::now() + std::chrono::seconds(10);
  while (rig.tables.mapped_count() > 1 && std::chrono::steady_clock::now() < give_up)
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  EXPECT_EQ(rig.tables.mapped_count(), 1);
}

// The Roomba's port vanishes 0.45 m before the door and the base drives on through it (its
// last command); when the port comes back, odometry carries the estimate past the door line:
// the cloud is carried into module 1 and the route planned again from there, without a loss
// (before, the estimate stayed in module 0's frame outside its map, jumped back inside, and the
// robot relocalized in the wrong module: the e2e port-drop test).
TEST(Mission, ADoorPassedWhileTheBaseWasOutOfReachIsCrossedToo) {
  Rig rig(site(), {4.6, 2.0, 0.0});
  rig.mission.start_at(0, {4.6, 2.0, 0.0});
  rig.mission.set_goal({1, {4.0, 2.0}});  // building (9.5, 2.0)
  ASSERT_TRUE(rig.tables.prepared(1));
  while (!rig.tables.ready(1)) std::this_thread::sleep_for(std::chrono::milliseconds(5));
  ASSERT_TRUE(rig.run_until([&] { return rig.world.truth().x >= 5.6; }, 20));
  ASSERT_EQ(rig.events.count("portal"), 0);
  rig.world.base_valid = false;
  rig.world.deaf = true;
  const core::TimePoint back = rig.clock.now() + std::chrono::milliseconds(2500);
  rig.run_until([&] { return rig.clock.now() >= back; }, 5);
  EXPECT_GT(rig.world.truth().x, 6.3) << "the base should have driven through the door";
  rig.world.base_valid = true;
  rig.world.deaf = false;
  const bool arrived = rig.run_until([&] { return rig.mission.state() == RunState::arrived; }, 60);
  if (!arrived)
    for (const auto& e : rig.events.events)
      std::printf("%.1f %s %s\n", e.t, e.kind.c_str(), e.detail.c_str());
  ASSERT_TRUE(arrived);
  EXPECT_EQ(rig.events.count("portal"), 1);
  EXPECT_EQ(rig.mission.stats().lost_events, 0u);
  EXPECT_EQ(rig.mission.module(), 1);
  EXPECT_LT(distance(rig.world.truth(), {9.5, 2.0}), 0.25);
}

TEST(Mission, RidesALiftAsTheContractSays) {
  testing::LiftSite lift;
  MissionConfig config;
  config.lift_ride_s_per_floor = 3;  // the world's ride below; the loop waits 3 * 1 + 2 s
  Rig rig(lift, {0.6, 2.5, 0.0}, config);
  rig.world.add_floor(lift.upper);
  rig.world.lift = testing::FakeWorld::Lift{4.0, 2.4, 3.6, 3.0};
  rig.mission.start_at(0, {0.6, 2.5, 0.0});
  rig.mission.set_goal({1, {5.0, 1.0}});
  ASSERT_TRUE(rig.tables.prepared(1));
  while (!rig.tables.ready(1)) std::this_thread::sleep_for(std::chrono::milliseconds(5));
  double worst_outside = 0;
  const bool arrived = rig.run_until(
      [&] {
        // Outside the car the estimate follows the truth (both frames coincide here).
        if (rig.mission.stats().cycles > 10 && rig.world.truth().y < 3.9)
          worst_outside =
              std::max(worst_outside, distance(rig.mission.pose(), rig.world.truth().position()));
        return rig.mission.state() == RunState::arrived;
      },
      120);
  std::string kinds;
  for (const auto& e : rig.events.events) kinds += e.kind + ":" + e.detail + "; ";
  ASSERT_TRUE(arrived) << kinds;
  EXPECT_EQ(rig.world.rides, 1);
  EXPECT_EQ(rig.world.floor(), 1);
  EXPECT_EQ(rig.mission.module(), 1);
  EXPECT_LT(distance(rig.world.truth(), {5.0, 1.0}), 0.2);
  EXPECT_LT(worst_outside, 0.25);
  for (Cue c : {Cue::lift_wait, Cue::lift_enter, Cue::lift_ride, Cue::lift_leave})
    EXPECT_TRUE(rig.cues.heard(c)) << to_string(c);
  EXPECT_EQ(rig.events.count("lift"), 5) << kinds;  // wait, enter, ride, leave, arrived
}

TEST(Mission, ASilentLidarStopsTheRobotAndItResumes) {
  Rig rig(site(), {1.0, 1.0, 0.0});
  rig.world.silent_from = core::time_at(3.0);
  rig.world.silent_to = core::time_at(6.0);
  rig.mission.start_at(0, {1.0, 1.0, 0.0});
  rig.mission.set_goal({0, {5.2, 1.0}});
  rig.run_until([&] { return rig.clock.now() >= core::time_at(4.5); }, 10);
  // Past scan_silence without a scan: stopped and saying why.
  EXPECT_EQ(rig.mission.state(), RunState::fault);
  EXPECT_EQ(rig.events.count("no_scan"), 1);
  EXPECT_TRUE(rig.mission.last_command().is_stop());
  const core::Pose2 held = rig.world.truth();
  rig.run_until([&] { return rig.clock.now() >= core::time_at(5.9); }, 5);
  EXPECT_LT(distance(rig.world.truth(), held.position()), 1e-9) << "it moved while blind";
  ASSERT_TRUE(rig.run_until([&] { return rig.mission.state() == RunState::arrived; }, 60));
  EXPECT_EQ(rig.events.count("resumed"), 1);
  EXPECT_LT(distance(rig.world.truth(), {5.2, 1.0}), 0.2);
}

TEST(Mission, AKidnapIsLostThenRelocalizedAndTheRouteReplanned) {
  const mcl::MclConfig mcl = global_mcl_config();
  Rig rig(site(), {1.0, 1.0, 0.0}, {}, mcl);
  rig.mission.start_at(0, {1.0, 1.0, 0.0});
  rig.mission.set_goal({0, {5.0, 1.0}});
  double tracking_lost = 0;
  rig.run_until(
      [&] {
        tracking_lost = std::max(tracking_lost, rig.mission.lost());
        return rig.clock.now() >= core::time_at(4.0);
      },
      10);
  ASSERT_EQ(rig.mission.state(), RunState::driving);
  std::printf("lost value while tracking: at most %.3f\n", tracking_lost);
  const double tracked_w_slow = rig.tables.current().localizer.filter().w_slow();
  rig.world.kidnap({3.5, 2.2, 2.0});
  double after = 0;
  ASSERT_TRUE(rig.run_until(
      [&] {
        after = std::max(after, rig.mission.lost());
        return rig.mission.state() == RunState::lost;
      },
      10));
  const double lost_at = rig.events.first("lost")->t;
  std::printf("lost value after the kidnap: %.3f, lost %.1f s later\n", after, lost_at - 4.0);
  EXPECT_TRUE(rig.cues.heard(Cue::lost));
  EXPECT_TRUE(rig.mission.last_command().v_mps == 0.0);  // on the spot
  ASSERT_TRUE(rig.run_until([&] { return rig.events.count("relocalized") == 1; }, 60));
  EXPECT_LT(rig.error_m(), 0.3);
  EXPECT_TRUE(rig.cues.heard(Cue::relocalized));
  // Seeded by the place search, from the first scan after the loss.
  EXPECT_EQ(rig.events.count("place_search"), 1);
  // The accepted cloud is measured against the tracking's fit from before the kidnap (its slow
  // average moves by alpha_slow per update: 1e-3), not against the probation's first scan.
  const double w_slow = rig.tables.current().localizer.filter().w_slow();
  EXPECT_NEAR(w_slow / tracked_w_slow, 1.0, 0.05) << w_slow << " against " << tracked_w_slow;
  ASSERT_TRUE(rig.run_until([&] { return rig.mission.state() == RunState::arrived; }, 60));
  EXPECT_LT(distance(rig.world.truth(), {5.0, 1.0}), 0.25);
  EXPECT_EQ(rig.mission.stats().lost_events, 1u);
  EXPECT_EQ(rig.events.count("start"), 2);  // the first plan and the replan
}

TEST(Mission, AnEstimateThatJumpsIsALossToo) {
  // The lost value out of reach (0.95) and the through-wall share too: augmented MCL's injection
  // finds the kidnapped robot by itself and the estimate leaps to it. A leap that odometry cannot
  // explain means the loop drove on a wrong pose until then: it must stop and relocalize as for any
  // loss, and accept the new pose only after the probation (run.verify_updates).
  mcl::MclConfig mcl = global_mcl_config();
  mcl.recovery.inject = true;  // off by default since issue 14; this test is about its leaps
  MissionConfig config;
  config.lost_threshold = 0.95;
  config.through_share = 1.0;  // and the through-wall test (its own test below)
  Rig rig(site(), {1.0, 1.0, 0.0}, config, mcl);
  rig.mission.start_at(0, {1.0, 1.0, 0.0});
  rig.mission.set_goal({0, {5.0, 1.0}});
  rig.run_until([&] { return rig.clock.now() >= core::time_at(4.0); }, 10);
  ASSERT_EQ(rig.mission.state(), RunState::driving);
  rig.world.kidnap({3.5, 2.2, 2.0});
  ASSERT_TRUE(rig.run_until([&] { return rig.mission.state() == RunState::lost; }, 20));
  const auto* lost = rig.events.first("lost");
  ASSERT_NE(lost, nullptr);
  EXPECT_EQ(lost->detail.rfind("estimate jumped", 0), 0u) << lost->detail;
  std::printf("%.1f s after the kidnap: %s\n", lost->t - 4.0, lost->detail.c_str());
  ASSERT_TRUE(rig.run_until([&] { return rig.events.count("relocalized") == 1; }, 60));
  EXPECT_LT(rig.error_m(), 0.3);
  ASSERT_TRUE(rig.run_until([&] { return rig.mission.state() == RunState::arrived; }, 60));
  EXPECT_LT(distance(rig.world.truth(), {5.0, 1.0}), 0.25);
}

TEST(Mission, ARelocalizationIsOnProbationBeforeTheRobotDrives) {
  // After the kidnap the cloud converges; the robot keeps turning on the spot for
  // run.verify_updates more updates before it says "relocalized" and drives.
  const mcl::MclConfig mcl = global_mcl_config();
  MissionConfig config;
  config.verify_updates = 15;
  Rig rig(site(), {1.0, 1.0, 0.0}, config, mcl);
  rig.mission.start_at(0, {1.0, 1.0, 0.0});
  rig.mission.set_goal({0, {5.0, 1.0}});
  rig.run_until([&] { return rig.clock.now() >= core::time_at(4.0); }, 10);
  rig.world.kidnap({3.5, 2.2, 2.0});
  ASSERT_TRUE(rig.run_until([&] { return rig.mission.state() == RunState::lost; }, 20));
  const std::uint64_t at_loss = rig.mission.stats().updates;
  ASSERT_TRUE(rig.run_until([&] { return rig.events.count("relocalized") == 1; }, 60));
  // The global localization's own updates plus the probation's.
  EXPECT_GE(rig.mission.stats().updates - at_loss, 16u);
  const auto* r = rig.events.first("relocalized");
  std::printf("relocalized after %llu updates: %s\n",
              static_cast<unsigned long long>(rig.mission.stats().updates - at_loss),
              r->detail.c_str());
  EXPECT_LT(rig.error_m(), 0.3);
}

TEST(Mission, AWrongStartIsFoundByTheBeamsThatPassThroughWalls) {
  // Started 1.2 m and 40 degrees from the truth with the resume's tight sigmas, as a stale or
  // wrong state file would: the cloud fits its first scans badly, and augmented MCL's lost value
  // measures the fit against those first scans, so it reads 0 from then on. The beams that reach
  // beyond the walls of the believed pose give it away (robot/scan_agreement.hpp).
  const mcl::MclConfig mcl = global_mcl_config();
  Rig rig(site(), {1.0, 1.0, 0.0}, {}, mcl);
  const double s = 0.05, st = 2 * std::numbers::pi / 180;
  rig.mission.start_at(0, {2.2, 1.4, 0.7}, Eigen::Vector3d(s * s, s * s, st * st).asDiagonal());
  rig.mission.set_goal({0, {5.0, 1.0}});
  ASSERT_TRUE(rig.run_until([&] { return rig.mission.stats().lost_events == 1; }, 20));
  const auto* lost = rig.events.first("lost");
  std::printf("found %.1f s after the start: %s\n", lost->t, lost->detail.c_str());
  EXPECT_NE(lost->detail.find("through walls"), std::string::npos) << lost->detail;
  ASSERT_TRUE(rig.run_until([&] { return rig.mission.state() == RunState::arrived; }, 90));
  EXPECT_LT(distance(rig.world.truth(), {5.0, 1.0}), 0.25);
}

TEST(Mission, ARobotThatCannotRelocalizeStandsStillAndAsksForItsPose) {
  // No convergence holds (a jump of 1 mm rejects every probation at its first update): after
  // run.relocalize_attempts failed probations the robot gives up, stands still, and says so;
  // the console's start pose (a set_start request) puts it back on its route.
  const mcl::MclConfig mcl = global_mcl_config();
  MissionConfig config;
  config.jump_m = 0.001;
  config.relocalize_attempts = 2;
  Rig rig(site(), {1.0, 1.0, 0.0}, config, mcl);
  rig.mission.start_global(0);
  rig.mission.set_goal({0, {5.0, 1.0}});
  ASSERT_TRUE(rig.run_until([&] { return rig.events.count("relocalization_failed") == 1; }, 120));
  EXPECT_EQ(rig.events.count("relocalizing"), 2);
  EXPECT_EQ(rig.mission.state(), RunState::lost);
  const core::Pose2 held = rig.world.truth();
  rig.run_until([] { return false; }, 5);
  EXPECT_LT(distance(rig.world.truth(), held.position()), 1e-9) << "it moved while stranded";
  EXPECT_NEAR(rig.world.truth().theta, held.theta, 1e-9) << "it kept turning";
  EXPECT_TRUE(rig.mission.last_command().is_stop());
  EXPECT_NE(rig.board.latest().message.find("set the pose"), std::string::npos)
      << "the console shows: " << rig.board.latest().message;
  Request start;
  start.kind = Request::Kind::set_start;
  start.module = 0;
  start.pose = rig.world.truth();
  rig.board.request(start);
  // (Tracking with this jump limit would be lost again at its first update; the request's
  // effect is what is tested: the pose is taken and the route planned from it.)
  const int starts = rig.events.count("start");
  ASSERT_TRUE(rig.run_until([&] { return rig.events.count("start_pose") == 1; }, 2));
  EXPECT_EQ(rig.events.count("start"), starts + 1) << "no route planned from the given pose";
}

TEST(Mission, TheStopPathStopsTheRobotAndSavesAStateThatResumes) {
  floorcast::testing::TempDir dir;
  const auto state = dir / "state.txt";
  core::Pose2 truth;
  {
    Rig rig(site(), {1.0, 1.0, 0.0}, {}, testing::test_mcl_config(), state);
    rig.mission.start_at(0, {1.0, 1.0, 0.0});
    rig.mission.set_goal({0, {5.0, 3.0}});
    rig.run_until([&] { return rig.clock.now() >= core::time_at(5.0); }, 10);
    ASSERT_EQ(rig.mission.state(), RunState::driving);
    ASSERT_FALSE(rig.mission.last_command().is_stop());
    EXPECT_GE(rig.mission.stats().state_writes, 2u);  // every 2 s
    rig.mission.shutdown();                           // what SIGTERM does
    EXPECT_TRUE(rig.world.commands.back().is_stop());
    EXPECT_TRUE(rig.board.closed());
    truth = rig.world.truth();
  }
  const RobotState s = read_state_file(state);
  EXPECT_EQ(s.module, 0);
  EXPECT_LT(std::hypot(s.pose.x - truth.x, s.pose.y - truth.y), 0.1);
  EXPECT_GT(s.covariance(0, 0), 0);
  EXPECT_NEAR(s.t_s, 5.0, 0.11);
  // --resume: a new run at the same place starts from the state and tracks.
  Rig again(site(), truth);
  again.mission.resume_from(s);
  again.run_until([] { return false; }, 2);
  EXPECT_TRUE(again.mission.localized());
  EXPECT_LT(again.error_m(), 0.1);
}

TEST(Mission, ARecordedRunReadsBackAndReplays) {
  floorcast::testing::TempDir dir;
  const auto flog = dir / "run.flog";
  core::Pose2 end;
  {
    logs::LogFileWriter writer(flog);
    Rig rig(site(), {1.0, 1.0, 0.0}, {}, testing::test_mcl_config(), {}, &writer.records());
    rig.mission.start_at(0, {1.0, 1.0, 0.0});
    rig.mission.set_goal({0, {4.5, 2.0}});
    ASSERT_TRUE(rig.run_until([&] { return rig.mission.state() == RunState::arrived; }, 60));
    end = rig.world.truth();
    writer.commit();
  }
  const logs::Log log = logs::read_log_file(flog);
  ASSERT_GT(log.scans.size(), 20u);
  EXPECT_GT(log.odometry.size(), log.scans.size());
  EXPECT_GT(log.estimates.size(), 10u);
  EXPECT_EQ(log.commands.size(), log.odometry.size());
  ASSERT_EQ(log.modules.size(), 1u);
  EXPECT_EQ(log.modules[0].module, 0);
  bool moved = false;
  for (const auto& c : log.commands) moved = moved || c.v_mps > 0.1;
  EXPECT_TRUE(moved);
  // `floorcast replay` of the recording: the same table, the recorded start.
  const auto table = artifacts::RayTable::open(site().floors() / "00" / "rays.h5");
  replay::ReplayOptions o;
  o.config = testing::test_mcl_config();
  o.initial = core::Pose2{1.0, 1.0, 0.0};
  const auto res = replay::replay_log(log, table.view(), o);
  ASSERT_EQ(res.track.size(), log.scans.size());
  const auto& last = res.track.back();
  EXPECT_LT(std::hypot(last.pose.x - end.x, last.pose.y - end.y), 0.15);
}

TEST(Mission, GlobalStartLocalizesOnTheSpotThenDrives) {
  const mcl::MclConfig mcl = global_mcl_config();
  Rig rig(site(), {4.0, 1.5, 1.0}, {}, mcl);
  rig.mission.start_global(0);
  rig.mission.set_goal({0, {1.0, 1.0}});
  EXPECT_EQ(rig.mission.state(), RunState::localizing);
  ASSERT_TRUE(rig.run_until([&] { return rig.mission.state() == RunState::arrived; }, 90));
  EXPECT_LT(distance(rig.world.truth(), {1.0, 1.0}), 0.25);
  EXPECT_EQ(rig.events.count("localized"), 1);
}

TEST(Mission, CsvSinksWriteTheContractsColumns) {
  floorcast::testing::TempDir dir;
  {
    EstimateCsv est(dir / "estimate.csv");
    EventCsv ev(dir / "events.csv");
    est.row(1.5, 3, {1, 2, 0.5});
    ev.event(1.5, "portal", "d0-1 to module 1");
    ev.event(2.0, "refused", "a, \"quoted\" reason");
    EXPECT_FALSE(std::filesystem::exists(dir / "estimate.csv"));  // until committed
    est.commit();
    ev.commit();
  }
  EXPECT_EQ(floorcast::testing::read_text(dir / "estimate.csv"),
            "t,module,x,y,theta\n1.500000,3,1.000000,2.000000,0.500000\n");
  EXPECT_EQ(floorcast::testing::read_text(dir / "events.csv"),
            "t,kind,detail\n1.500000,portal,d0-1 to module 1\n"
            "2.000000,refused,\"a, \"\"quoted\"\" reason\"\n");
}

// run.* keys in m, deg, s, m/s and rad/s take the unit suffixes of --set on the localization
// keys and of every tool's options (issue 14); a bare number stays in the key's unit, a unit of
// another kind is refused naming the key and the value.
TEST(MissionConfig, OverridesTakeUnitsOfTheKeysKind) {
  MissionConfig c;
  apply_mission_override(c, "run.jump_m=30cm");
  EXPECT_DOUBLE_EQ(c.jump_m, 0.3);
  apply_mission_override(c, "run.jump_m=0.4");  // bare: metres, the key's unit
  EXPECT_DOUBLE_EQ(c.jump_m, 0.4);
  apply_mission_override(c, "run.jump_deg=0.5rad");
  EXPECT_NEAR(c.jump_rad, 0.5, 1e-15);
  apply_mission_override(c, "run.jump_deg=20");  // bare: degrees
  EXPECT_NEAR(c.jump_rad, 20 * std::numbers::pi / 180, 1e-15);
  apply_mission_override(c, "run.period_s=50ms");
  EXPECT_EQ(c.period, std::chrono::milliseconds(50));
  apply_mission_override(c, "run.max_v_mps=200mm/s");
  EXPECT_DOUBLE_EQ(c.follower.max_v_mps, 0.2);
  apply_mission_override(c, "run.relocalize_turn_radps=30deg/s");
  EXPECT_NEAR(c.relocalize_turn_radps, std::numbers::pi / 6, 1e-15);
  apply_mission_override(c, "run.lost_scans=4");
  EXPECT_EQ(c.lost_scans, 4);
  const auto error_of = [&](const char* assignment) {
    try {
      apply_mission_override(c, assignment);
    } catch (const core::Error& e) {
      return std::string(e.what());
    }
    return std::string("(accepted)");
  };
  EXPECT_EQ(error_of("run.jump_m=30deg"),
            "--set run.jump_m: '30deg' is an angle, but the key is a length in m (a bare number, "
            "or mm, cm, m)");
  EXPECT_EQ(error_of("run.period_s=2m"),
            "--set run.period_s: '2m' is a length, but the key is a duration in s (a bare "
            "number, or ms, s)");
  EXPECT_EQ(error_of("run.lost_scans=3s"),
            "--set run.lost_scans: '3s': this key takes a bare number (scans), without a unit");
  EXPECT_EQ(error_of("run.jump_m=abc"),
            "--set run.jump_m: 'abc' is not a number (m, or with a unit: mm, cm, m)");
  EXPECT_DOUBLE_EQ(c.jump_m, 0.4);  // a refused override changes nothing
}

TEST(MissionConfig, OverridesByKeyAndRefusesUnknownOnes) {
  MissionConfig c;
  apply_mission_override(c, "run.lost_threshold=0.7");
  apply_mission_override(c, "run.period_s=0.05");
  apply_mission_override(c, "run.max_v_mps=0.2");
  EXPECT_DOUBLE_EQ(c.lost_threshold, 0.7);
  EXPECT_EQ(c.period, std::chrono::milliseconds(50));
  EXPECT_DOUBLE_EQ(c.follower.max_v_mps, 0.2);
  EXPECT_THROW(apply_mission_override(c, "run.nope=1"), core::Error);
  EXPECT_THROW(apply_mission_override(c, "run.lost_threshold=abc"), core::Error);
  c.lost_threshold = 1.5;
  EXPECT_THROW(c.validate(), core::Error);
  EXPECT_GT(mission_config_fields().size(), 20u);
}

TEST(MissionConfig, EveryKeyIsDocumented) {
  const std::string doc = floorcast::testing::read_text(FLOORCAST_DOCS_DIR "/parameters.md");
  for (const auto& f : mission_config_fields())
    EXPECT_NE(doc.find("| `run." + f.key + "` | " + f.unit + " |"), std::string::npos) << f.key;
}

}  // namespace
}  // namespace floorcast::robot
