#include "floorcast/console/json.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "floorcast/core/error.hpp"

namespace floorcast::console {
namespace {

TEST(JsonWriter, WritesNestedContainersWithCommas) {
  JsonWriter w;
  w.begin_object().key("a").value(1).key("b").begin_array().value(true).value("x").null();
  w.begin_object().end_object().end_array().key("c").value(std::uint64_t{18446744073709551615u});
  w.end_object();
  EXPECT_EQ(w.str(), R"({"a":1,"b":[true,"x",null,{}],"c":18446744073709551615})");
}

TEST(JsonWriter, EscapesStrings) {
  JsonWriter w;
  w.value("q\"b\\n\nt\tc\x01 é");
  EXPECT_EQ(w.str(), "\"q\\\"b\\\\n\\nt\\tc\\u0001 \xc3\xa9\"");
}

TEST(JsonWriter, NumbersKeepSevenDigitsAndNonFiniteIsNull) {
  JsonWriter w;
  w.begin_array().value(0.1).value(12.345678).value(-3.0).value(1e-9);
  w.value(std::numeric_limits<double>::quiet_NaN()).value(std::numeric_limits<double>::infinity());
  w.end_array();
  EXPECT_EQ(w.str(), "[0.1,12.34568,-3,1e-09,null,null]");
}

TEST(FlatObject, ReadsStringsAndNumbers) {
  const auto o = parse_flat_object(
      " {\"kind\" : \"set_goal\", \"x\":-1.5e1,\"y\":0, \"s\":\"a\\u00e9\\ud83d\\ude00\\n\"} ");
  ASSERT_EQ(o.members.size(), 4u);
  EXPECT_EQ(std::get<std::string>(o.members.at("kind")), "set_goal");
  EXPECT_EQ(std::get<double>(o.members.at("x")), -15.0);
  EXPECT_EQ(std::get<double>(o.members.at("y")), 0.0);
  EXPECT_EQ(std::get<std::string>(o.members.at("s")), "a\xc3\xa9\xf0\x9f\x98\x80\n");
  EXPECT_TRUE(parse_flat_object("{}").members.empty());
}

std::string refusal(std::string_view text) {
  try {
    parse_flat_object(text);
  } catch (const core::Error& e) {
    return e.what();
  }
  return "accepted";
}

TEST(FlatObject, RefusesWhatIsNotOneFlatObject) {
  EXPECT_EQ(refusal(""), "malformed JSON: expected '{' (the request is a JSON object) at the end");
  EXPECT_EQ(refusal("[1]"),
            "malformed JSON: expected '{' (the request is a JSON object) at byte 0");
  EXPECT_EQ(refusal("{\"a\":1"), "malformed JSON: expected ',' or '}' at the end");
  EXPECT_EQ(refusal("{\"a\":1} x"),
            "malformed JSON: expected the end of the body after the "
            "object at byte 8");
  EXPECT_EQ(refusal("{\"a\":1,}"),
            "malformed JSON: expected a member name in double quotes at "
            "byte 7");
  EXPECT_EQ(refusal("{a:1}"), "malformed JSON: expected a member name in double quotes at byte 1");
  EXPECT_EQ(refusal("{\"a\" 1}"), "malformed JSON: expected ':' after the member name at byte 5");
  EXPECT_EQ(refusal("{\"a\":{}}"), "member \"a\": expected a string or a number at byte 5");
  EXPECT_EQ(refusal("{\"a\":[1]}"), "member \"a\": expected a string or a number at byte 5");
  EXPECT_EQ(refusal("{\"a\":true}"), "member \"a\": expected a string or a number at byte 5");
  EXPECT_EQ(refusal("{\"a\":null}"), "member \"a\": expected a string or a number at byte 5");
  EXPECT_EQ(refusal("{\"a\":1,\"a\":2}"), "member \"a\" given twice");
}

TEST(FlatObject, RefusesMalformedNumbersAndStrings) {
  EXPECT_EQ(refusal("{\"a\":01}"), "malformed JSON: expected ',' or '}' at byte 6");
  EXPECT_EQ(refusal("{\"a\":1.}"), "malformed JSON: expected a digit after '.' at byte 7");
  EXPECT_EQ(refusal("{\"a\":-}"), "malformed JSON: expected a digit at byte 6");
  EXPECT_EQ(refusal("{\"a\":1e}"), "malformed JSON: expected a digit in the exponent at byte 7");
  EXPECT_EQ(refusal("{\"a\":+1}"), "member \"a\": expected a string or a number at byte 5");
  EXPECT_EQ(refusal("{\"a\":1e999}"), "malformed JSON: expected a finite number at byte 5");
  EXPECT_EQ(refusal("{\"a\":NaN}"), "member \"a\": expected a string or a number at byte 5");
  EXPECT_EQ(refusal("{\"a\":\"x"), "malformed JSON: expected a closing '\"' at the end");
  EXPECT_EQ(refusal("{\"a\":\"\n\"}"),
            "malformed JSON: expected no control character inside a string at byte 6");
  EXPECT_EQ(refusal("{\"a\":\"\\x\"}"),
            "malformed JSON: expected an escape (\\\" \\\\ \\/ \\b \\f \\n \\r \\t \\u) at byte 7");
  EXPECT_EQ(refusal("{\"a\":\"\\u12g4\"}"),
            "malformed JSON: expected four hex digits after \\u at byte 10");
  EXPECT_EQ(refusal("{\"a\":\"\\ud800\"}"),
            "malformed JSON: expected a low surrogate after a high surrogate at byte 12");
  EXPECT_EQ(refusal("{\"a\":\"\\udc00\"}"),
            "malformed JSON: expected no lone low surrogate at byte 12");
}

TEST(FlatObject, RefusesOversizedBodiesAndTooManyMembers) {
  EXPECT_EQ(refusal(std::string(FlatObject::kMaxBytes + 1, ' ')),
            "request body of 4097 bytes (at most 4096)");
  std::string many = "{";
  for (int i = 0; i <= int(FlatObject::kMaxMembers); ++i)
    many += (i ? ",\"m" : "\"m") + std::to_string(i) + "\":1";
  many += "}";
  EXPECT_EQ(refusal(many), "more than 16 members");
}

}  // namespace
}  // namespace floorcast::console
