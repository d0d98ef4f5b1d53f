// The run loop allocates nothing per cycle once warmed up (issue 12): every operator new of this
// binary is counted (floorcast::counting_new) while Mission cycles drive the fake robot along a
// route with scans, odometry-only cycles, status publications and telemetry.
#include <gtest/gtest.h>

#include "floorcast/testing/allocations.hpp"
#include "mission_fixture.hpp"

namespace floorcast::robot {
namespace {

TEST(MissionAllocation, ACycleAllocatesNothingOnceWarm) {
  testing::Site site;
  MissionConfig config;
  testing::Rig rig(site, {1.0, 1.0, 0.0}, config, testing::test_mcl_config(), {}, nullptr,
                   /*keep_events=*/false);
  rig.world.keep_commands = false;
  rig.mission.start_at(0, {1.0, 1.0, 0.0});
  rig.mission.set_goal({0, {5.2, 3.0}});
  rig.run_until([] { return false; }, 3.0);  // warm up: storage grows to its size
  ASSERT_EQ(rig.mission.state(), RunState::driving);
  const auto cycles = rig.mission.stats().cycles;
  const long before = floorcast::testing::allocation_count();
  rig.run_until([] { return false; }, 5.0);
  const long after = floorcast::testing::allocation_count();
  EXPECT_EQ(rig.mission.state(), RunState::driving);
  EXPECT_EQ(rig.mission.stats().cycles - cycles, 50u);
  EXPECT_GT(rig.telemetry.scans, 20);
  EXPECT_EQ(after - before, 0) << "allocations in 50 cycles";
}

}  // namespace
}  // namespace floorcast::robot
