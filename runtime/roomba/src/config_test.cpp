#include "floorcast/roomba/config.hpp"

#include <gtest/gtest.h>

#include <string>

#include "floorcast/core/error.hpp"

namespace floorcast::roomba {
namespace {

std::string refusal(std::string_view text) {
  try {
    (void)parse_roomba_config(text, "robot.yaml");
  } catch (const core::Error& e) {
    return e.what();
  }
  return "accepted";
}

TEST(RoombaConfig, EmptyIsTheFiveHundredSeriesDefaults) {
  const RoombaConfig c = parse_roomba_config("", "robot.yaml");
  EXPECT_EQ(c.baud, 115200);
  EXPECT_EQ(c.driver.wheels.counts_per_rev, 508.8);
  EXPECT_EQ(c.driver.wheels.wheel_base_m, 0.235);
  EXPECT_EQ(c.driver.mode, Mode::safe);
}

TEST(RoombaConfig, CalibratedConstantsLimitsAndTimeouts) {
  const RoombaConfig c = parse_roomba_config(R"(roomba:
  baud: 57600
  mode: full
  counts_per_rev: 510.2
  wheel_diameter_m: 0.0715
  wheel_base_m: 0.2381
  max_wheel_speed_mps: 0.3
  max_accel_mps2: 0.5
  watchdog_s: 0.25
)",
                                             "robot.yaml");
  EXPECT_EQ(c.baud, 57600);
  EXPECT_EQ(c.driver.mode, Mode::full);
  EXPECT_DOUBLE_EQ(c.driver.wheels.counts_per_rev, 510.2);
  EXPECT_DOUBLE_EQ(c.driver.wheels.wheel_diameter_m, 0.0715);
  EXPECT_DOUBLE_EQ(c.driver.wheels.wheel_base_m, 0.2381);
  EXPECT_DOUBLE_EQ(c.driver.max_wheel_speed_mps, 0.3);
  EXPECT_DOUBLE_EQ(c.driver.max_accel_mps2, 0.5);
  EXPECT_EQ(c.driver.watchdog, core::seconds(0.25));
}

// The unit convention of --set and the other YAML files (issue 14): a key's bare number is in
// the unit its name carries, a value with a unit of that kind converts, another kind is refused.
TEST(RoombaConfig, ValuesTakeUnitsOfTheKeysKind) {
  const RoombaConfig c = parse_roomba_config(R"(roomba:
  wheel_base_m: 23.6cm
  wheel_diameter_m: 72mm
  max_wheel_speed_mps: 400mm/s
  max_turn_rate_radps: 90deg/s
  watchdog_s: 700ms
  stream_timeout_s: 2
)",
                                             "robot.yaml");
  EXPECT_DOUBLE_EQ(c.driver.wheels.wheel_base_m, 0.236);
  EXPECT_DOUBLE_EQ(c.driver.wheels.wheel_diameter_m, 0.072);
  EXPECT_DOUBLE_EQ(c.driver.max_wheel_speed_mps, 0.4);
  EXPECT_NEAR(c.driver.max_turn_rate_radps, 3.14159265358979 / 2, 1e-12);
  EXPECT_EQ(c.driver.watchdog, core::seconds(0.7));
  EXPECT_EQ(c.driver.stream_timeout, core::seconds(2.0));
  EXPECT_EQ(refusal("roomba:\n  wheel_base_m: 23deg\n"),
            "robot.yaml:2: roomba.wheel_base_m: '23deg' is an angle, but the key is a length in m "
            "(a bare number, or mm, cm, m)");
  EXPECT_EQ(refusal("roomba:\n  counts_per_rev: 508cm\n"),
            "robot.yaml:2: roomba.counts_per_rev: '508cm' is not a finite number");
}

TEST(RoombaConfig, RefusalsNameTheLineAndTheKey) {
  EXPECT_NE(
      refusal("roomba:\n  wheel_bas_m: 0.2\n").find("robot.yaml:2: unknown key roomba.wheel_bas_m"),
      std::string::npos);
  EXPECT_NE(refusal("roomba:\n  baud: 9600\n").find("robot.yaml:2: roomba.baud"),
            std::string::npos);
  EXPECT_NE(refusal("roomba:\n  mode: turbo\n").find("roomba.mode: 'turbo'"), std::string::npos);
  EXPECT_NE(refusal("roomba:\n  max_wheel_speed_mps: fast\n")
                .find("robot.yaml:2: roomba.max_wheel_speed_mps"),
            std::string::npos);
  // Out of the model's range: the driver's own rule, with the file named.
  EXPECT_NE(refusal("roomba:\n  max_wheel_speed_mps: 0.9\n")
                .find("robot.yaml: roomba: max_wheel_speed_mps 0.9"),
            std::string::npos);
  EXPECT_NE(refusal("motion:\n  alpha1: 1\n").find("unknown section 'motion'"), std::string::npos);
  EXPECT_NE(refusal("roomba: [1, 2").find("not valid YAML"), std::string::npos);
}

}  // namespace
}  // namespace floorcast::roomba
