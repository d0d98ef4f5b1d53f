#include "floorcast/core/units.hpp"

#include <gtest/gtest.h>

#include <numbers>

#include "floorcast/core/error.hpp"

namespace floorcast::core {
namespace {

TEST(ParseLength, AcceptsUnits) {
  EXPECT_DOUBLE_EQ(parse_length_m("5cm", "--res"), 0.05);
  EXPECT_DOUBLE_EQ(parse_length_m("50mm", "--res"), 0.05);
  EXPECT_DOUBLE_EQ(parse_length_m("0.05", "--res"), 0.05);
  EXPECT_DOUBLE_EQ(parse_length_m("12m", "--max-range"), 12.0);
  EXPECT_DOUBLE_EQ(parse_length_m(" 1.5 m ", "x"), 1.5);
}

TEST(ParseLength, RejectsGarbageNamingTheOption) {
  for (const char* bad : {"", "cm", "5 furlongs", "abc", "nan", "1e999"}) {
    try {
      parse_length_m(bad, "--res");
      FAIL() << "accepted '" << bad << "'";
    } catch (const Error& e) {
      EXPECT_NE(std::string(e.what()).find("--res"), std::string::npos) << e.what();
    }
  }
}

TEST(ParseLength, PlusSignAndTabs) {
  EXPECT_DOUBLE_EQ(parse_length_m("+30cm", "x"), 0.3);
  EXPECT_DOUBLE_EQ(parse_length_m("\t-2mm\t", "x"), -0.002);
}

TEST(ParseAngle, BareNumbersAreRadians) {
  EXPECT_DOUBLE_EQ(parse_angle_rad("1.5", "--initial theta"), 1.5);
  EXPECT_DOUBLE_EQ(parse_angle_rad("0.5rad", "x"), 0.5);
  EXPECT_DOUBLE_EQ(parse_angle_rad("90deg", "x"), std::numbers::pi / 2);
  EXPECT_DOUBLE_EQ(parse_angle_rad(" -20 deg ", "x"), -20 * std::numbers::pi / 180);
  EXPECT_DOUBLE_EQ(parse_angle_rad("+45\xC2\xB0", "x"), std::numbers::pi / 4);
}

TEST(ParseAngle, RejectsGarbageAndLengthUnitsNamingTheOption) {
  for (const char* bad : {"", "deg", "90 degrees", "30cm", "1.5m", "inf", "1e400deg", "nan"}) {
    try {
      parse_angle_rad(bad, "--mount yaw");
      FAIL() << "accepted '" << bad << "'";
    } catch (const Error& e) {
      EXPECT_NE(std::string(e.what()).find("--mount yaw"), std::string::npos) << e.what();
    }
  }
  try {
    parse_angle_rad("30cm", "--mount yaw");
  } catch (const Error& e) {
    EXPECT_EQ(std::string(e.what()), "--mount yaw: unknown angle unit 'cm': expected deg or rad");
  }
}

TEST(ParseLength, AngleUnitsAreNotLengths) {
  try {
    parse_length_m("90deg", "--res");
    FAIL();
  } catch (const Error& e) {
    EXPECT_EQ(std::string(e.what()), "--res: unknown length unit 'deg': expected mm, cm or m");
  }
}

// Configuration keys (issue 14 "Units disagree between tools"): the unit is the key's, a bare
// number is in it, a unit of the same kind converts, any other unit is refused by name.
TEST(UnitOfKey, ReadsTheUnitFromTheName) {
  EXPECT_EQ(unit_of_key("sensor.max_range_m"), "m");
  EXPECT_EQ(unit_of_key("mount_yaw_deg"), "deg");
  EXPECT_EQ(unit_of_key("watchdog_s"), "s");
  EXPECT_EQ(unit_of_key("max_wheel_speed_mps"), "m/s");
  EXPECT_EQ(unit_of_key("max_turn_rate_radps"), "rad/s");
  EXPECT_EQ(unit_of_key("sensor.lambda_short_per_m"), "");  // a rate per metre, not a length
  EXPECT_EQ(unit_of_key("max_accel_mps2"), "");
  EXPECT_EQ(unit_of_key("particles.count"), "");
}

TEST(ParseInUnit, BareNumbersAreInTheKeysUnitAndUnitsOfItsKindConvert) {
  EXPECT_DOUBLE_EQ(parse_in_unit("0.3", "m", "k"), 0.3);
  EXPECT_DOUBLE_EQ(parse_in_unit("30cm", "m", "k"), 0.3);
  EXPECT_DOUBLE_EQ(parse_in_unit(" 300 mm ", "m", "k"), 0.3);
  EXPECT_DOUBLE_EQ(parse_in_unit("+2m", "m", "k"), 2.0);
  EXPECT_DOUBLE_EQ(parse_in_unit("30", "deg", "k"), 30.0);
  EXPECT_NEAR(parse_in_unit("0.5rad", "deg", "k"), 0.5 * 180 / std::numbers::pi, 1e-12);
  EXPECT_DOUBLE_EQ(parse_in_unit("90\xC2\xB0", "deg", "k"), 90.0);
  EXPECT_NEAR(parse_in_unit("90deg", "rad", "k"), std::numbers::pi / 2, 1e-15);
  EXPECT_DOUBLE_EQ(parse_in_unit("500ms", "s", "k"), 0.5);
  EXPECT_DOUBLE_EQ(parse_in_unit("2s", "s", "k"), 2.0);
  EXPECT_DOUBLE_EQ(parse_in_unit("200mm/s", "m/s", "k"), 0.2);
  EXPECT_NEAR(parse_in_unit("30deg/s", "rad/s", "k"), std::numbers::pi / 6, 1e-15);
  EXPECT_DOUBLE_EQ(parse_in_unit("3", "scans", "k"), 3.0);  // a count: bare numbers only
  EXPECT_DOUBLE_EQ(parse_in_unit("0.7", "", "k"), 0.7);
}

TEST(ParseInUnit, RefusesAnotherKindAnUnknownUnitAndUnitsOnCountsNamingKeyAndValue) {
  const auto error_of = [](std::string_view text, std::string_view unit) {
    try {
      parse_in_unit(text, unit, "--set run.jump_m");
    } catch (const Error& e) {
      return std::string(e.what());
    }
    return std::string("(accepted)");
  };
  EXPECT_EQ(error_of("30deg", "m"),
            "--set run.jump_m: '30deg' is an angle, but the key is a length in m (a bare number, "
            "or mm, cm, m)");
  EXPECT_EQ(error_of("5cm", "deg"),
            "--set run.jump_m: '5cm' is a length, but the key is an angle in deg (a bare number, "
            "or rad, deg)");
  EXPECT_EQ(error_of("2m/s", "s"),
            "--set run.jump_m: '2m/s' is a speed, but the key is a duration in s (a bare number, "
            "or ms, s)");
  EXPECT_EQ(error_of("3ft", "m"),
            "--set run.jump_m: '3ft': unknown unit 'ft' for a length (mm, cm, m; a bare number is "
            "in m)");
  EXPECT_EQ(error_of("3m", "scans"),
            "--set run.jump_m: '3m': this key takes a bare number (scans), without a unit");
  EXPECT_EQ(error_of("abc", "m"),
            "--set run.jump_m: 'abc' is not a number (m, or with a unit: mm, cm, m)");
  for (const char* bad : {"", "m", "inf", "nan", "1e999m"})
    EXPECT_NE(error_of(bad, "m").find("--set run.jump_m: '"), std::string::npos) << bad;
}

}  // namespace
}  // namespace floorcast::core
