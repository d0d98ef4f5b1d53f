#include "floorcast/core/parse.hpp"

#include <charconv>
#include <cmath>

#include "floorcast/core/error.hpp"
#include "floorcast/core/limits.hpp"
#include "floorcast/core/units.hpp"

namespace floorcast::core {
namespace {

std::string_view trim(std::string_view s) {
  while (!s.empty() && (s.front() == ' ' || s.front() == '\t')) s.remove_prefix(1);
  while (!s.empty() && (s.back() == ' ' || s.back() == '\t')) s.remove_suffix(1);
  return s;
}

// The element's label in messages: "--initial x" names the part of the option that is wrong.
std::string part(std::string_view what, std::string_view name) { return str_cat(what, " ", name); }

// The comma-separated items of text, trimmed, empty ones included (the callers name them).
std::vector<std::string_view> comma_items(std::string_view text) {
  std::vector<std::string_view> out;
  std::size_t start = 0;
  while (true) {
    const std::size_t comma = text.find(',', start);
    out.push_back(
        trim(text.substr(start, comma == std::string_view::npos ? text.npos : comma - start)));
    if (comma == std::string_view::npos) return out;
    start = comma + 1;
  }
}

void check_count(std::string_view text, std::string_view what, std::size_t n, std::size_t min_count,
                 std::size_t max_count) {
  if (n >= min_count && n <= max_count) return;
  if (min_count == max_count) fail(what, ": '", text, "' has ", n, " values; expected ", min_count);
  fail(what, ": '", text, "' has ", n, " values; expected ", min_count, " to ", max_count);
}

}  // namespace

std::vector<std::string_view> split_list(std::string_view text, std::string_view what,
                                         std::size_t min_count, std::size_t max_count) {
  std::vector<std::string_view> out = comma_items(text);
  for (std::size_t i = 0; i < out.size(); ++i)
    if (out[i].empty()) fail(what, ": '", text, "': element ", i + 1, " is empty");
  check_count(text, what, out.size(), min_count, max_count);
  return out;
}

std::vector<double> parse_number_list(std::string_view text, std::string_view what,
                                      std::size_t min_count, std::size_t max_count) {
  std::vector<double> out;
  for (const std::string_view item : comma_items(text)) {
    double v = 0;
    const auto [end, ec] = std::from_chars(item.data(), item.data() + item.size(), v);
    if (item.empty() || ec != std::errc() || end != item.data() + item.size() || !std::isfinite(v))
      fail(what, ": '", text, "': element ", out.size() + 1, " ('", item,
           "') is not a finite number");
    out.push_back(v);
  }
  check_count(text, what, out.size(), min_count, max_count);
  return out;
}

Vec2 parse_point(std::string_view text, std::string_view what) {
  const auto v = split_list(text, what, 2, 2);
  const std::string wx = part(what, "x"), wy = part(what, "y");
  return {parse_length_m(v[0], wx), parse_length_m(v[1], wy)};
}

Pose2 parse_pose(std::string_view text, std::string_view what) {
  const auto v = split_list(text, what, 3, 3);
  const std::string wx = part(what, "x"), wy = part(what, "y"), wt = part(what, "theta");
  return {parse_length_m(v[0], wx), parse_length_m(v[1], wy),
          limits::kHeading.check(parse_angle_rad(v[2], wt), wt)};
}

PoseSigma parse_pose_sigma(std::string_view text, std::string_view what) {
  const auto v = split_list(text, what, 3, 3);
  const std::string wx = part(what, "x"), wy = part(what, "y"), wt = part(what, "theta");
  return {limits::kFloorLength.check(parse_length_m(v[0], wx), wx),
          limits::kFloorLength.check(parse_length_m(v[1], wy), wy),
          limits::kHeadingSigma.check(parse_angle_rad(v[2], wt), wt)};
}

}  // namespace floorcast::core
