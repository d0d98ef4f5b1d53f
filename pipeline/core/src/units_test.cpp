#include "floorcast/core/units.hpp"

#include <gtest/gtest.h>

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

}  // namespace
}  // namespace floorcast::core
