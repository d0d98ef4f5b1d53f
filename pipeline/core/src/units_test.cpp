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

}  // namespace
}  // namespace floorcast::core
