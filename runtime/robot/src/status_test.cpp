#include "floorcast/robot/status.hpp"

#include <gtest/gtest.h>

#include <thread>

#include "floorcast/robot/cues.hpp"

namespace floorcast::robot {
namespace {

TEST(StatusBoard, PublishNumbersEachStatusAndWakesAWaiter) {
  StatusBoard board;
  Status got;
  EXPECT_FALSE(board.wait_newer(0, std::chrono::milliseconds(1), got));
  std::thread loop([&] {
    Status s;
    s.module = 3;
    s.particles.resize(10);
    board.publish(s);
  });
  ASSERT_TRUE(board.wait_newer(0, std::chrono::seconds(10), got));
  loop.join();
  EXPECT_EQ(got.sequence, 1u);
  EXPECT_EQ(got.module, 3);
  EXPECT_EQ(got.particles.size(), 10u);
  EXPECT_FALSE(board.wait_newer(1, std::chrono::milliseconds(1), got));
}

TEST(StatusBoard, RequestsComeOutInOrderAndAFloodIsBounded) {
  StatusBoard board;
  for (int i = 0; i < 1000; ++i) board.request({Request::Kind::set_goal, i, {}});
  Request r;
  int n = 0;
  while (board.take_request(r)) EXPECT_EQ(r.module, n++);
  EXPECT_EQ(n, 64);
}

TEST(StatusBoard, CloseReleasesWaiters) {
  StatusBoard board;
  std::thread closer([&] { board.close(); });
  Status got;
  EXPECT_FALSE(board.wait_newer(0, std::chrono::seconds(30), got));
  closer.join();
  EXPECT_TRUE(board.closed());
}

TEST(Cues, ArrivalPlaysTheProgressHundredSound) {
  EXPECT_STREQ(to_string(Cue::arrived), "progress-100");
  EXPECT_STREQ(to_string(Cue::progress_25), "progress-25");
}

}  // namespace
}  // namespace floorcast::robot
