#include "floorcast/core/parse.hpp"

#include <charconv>
#include <cmath>

#include "floorcast/core/error.hpp"

namespace floorcast::core {
namespace {

std::string_view trim(std::string_view s) {
  while (!s.empty() && (s.front() == ' ' || s.front() == '\t')) s.remove_prefix(1);
  while (!s.empty() && (s.back() == ' ' || s.back() == '\t')) s.remove_suffix(1);
  return s;
}

}  // namespace

std::vector<double> parse_number_list(std::string_view text, std::string_view what,
                                      std::size_t min_count, std::size_t max_count) {
  std::vector<double> out;
  std::size_t start = 0;
  while (true) {
    const std::size_t comma = text.find(',', start);
    const std::string_view item =
        trim(text.substr(start, comma == std::string_view::npos ? text.npos : comma - start));
    double v = 0;
    const auto [end, ec] = std::from_chars(item.data(), item.data() + item.size(), v);
    if (item.empty() || ec != std::errc() || end != item.data() + item.size() || !std::isfinite(v))
      fail(what, ": '", text, "': element ", out.size() + 1, " ('", item,
           "') is not a finite number");
    out.push_back(v);
    if (comma == std::string_view::npos) break;
    start = comma + 1;
  }
  if (out.size() < min_count || out.size() > max_count) {
    if (min_count == max_count)
      fail(what, ": '", text, "' has ", out.size(), " values; expected ", min_count);
    fail(what, ": '", text, "' has ", out.size(), " values; expected ", min_count, " to ",
         max_count);
  }
  return out;
}

Vec2 parse_point(std::string_view text, std::string_view what) {
  const auto v = parse_number_list(text, what, 2, 2);
  return {v[0], v[1]};
}

Pose2 parse_pose(std::string_view text, std::string_view what) {
  const auto v = parse_number_list(text, what, 3, 3);
  return {v[0], v[1], v[2]};
}

}  // namespace floorcast::core
