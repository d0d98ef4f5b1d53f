#include "floorcast/robot/state_file.hpp"

#include <gtest/gtest.h>

#include "floorcast/core/error.hpp"
#include "floorcast/testing/testing.hpp"

namespace floorcast::robot {
namespace {

TEST(StateFile, RoundTripsAndIsWrittenAtomically) {
  floorcast::testing::TempDir dir;
  RobotState s;
  s.module = 7;
  s.pose = {12.5, -3.25, 1.25};
  s.covariance << 0.01, 0.002, 0.0, 0.002, 0.02, 0.001, 0.0, 0.001, 0.003;
  s.t_s = 123.456;
  write_state_file(dir / "state", s);
  EXPECT_EQ(floorcast::testing::count_files(dir.path()), 1);  // no temporary left
  const RobotState b = read_state_file(dir / "state");
  EXPECT_EQ(b.module, 7);
  EXPECT_NEAR(b.pose.x, 12.5, 1e-6);
  EXPECT_NEAR(b.pose.y, -3.25, 1e-6);
  EXPECT_NEAR(b.pose.theta, 1.25, 1e-8);
  EXPECT_NEAR((b.covariance - s.covariance).cwiseAbs().maxCoeff(), 0.0, 1e-12);
  EXPECT_NEAR(b.t_s, 123.456, 1e-6);
}

TEST(StateFile, RefusesWhatIsMissingOrMalformed) {
  floorcast::testing::TempDir dir;
  auto bad = [&](const std::string& text, const std::string& want) {
    floorcast::testing::write_text(dir / "s", text);
    try {
      read_state_file(dir / "s");
      ADD_FAILURE() << "accepted: " << text;
    } catch (const core::Error& e) {
      EXPECT_NE(std::string(e.what()).find(want), std::string::npos) << e.what();
    }
  };
  const std::string good =
      "floorcast-state 1\nmodule=1\nx=1\ny=2\ntheta=0\ncovariance=1,0,0,0,1,0,0,0,1\nt=3\n";
  floorcast::testing::write_text(dir / "s", good);
  EXPECT_EQ(read_state_file(dir / "s").module, 1);
  bad("", "header");
  bad("floorcast-state 1\nmodule=1\nx=1\ny=2\ntheta=0\nt=3\n", "no 'covariance'");
  bad("floorcast-state 1\nmodule=a\n", "s:2: module");
  bad(good + "speed=3\n", "unknown key");
  bad("floorcast-state 1\nmodule=1\nx=1\ny=2\ntheta=0\ncovariance=1,5,0,0,1,0,0,0,1\nt=3\n",
      "symmetric");
  EXPECT_THROW(read_state_file(dir / "missing"), core::Error);
}

}  // namespace
}  // namespace floorcast::robot
