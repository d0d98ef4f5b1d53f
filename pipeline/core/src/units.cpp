#include "floorcast/core/units.hpp"

#include <charconv>
#include <cmath>
#include <numbers>
#include <string>

#include "floorcast/core/error.hpp"

namespace floorcast::core {
namespace {

std::string_view trim(std::string_view s) {
  while (!s.empty() && (s.front() == ' ' || s.front() == '\t')) s.remove_prefix(1);
  while (!s.empty() && (s.back() == ' ' || s.back() == '\t')) s.remove_suffix(1);
  return s;
}

// A finite number followed by an optional unit (spaces between allowed), scaled by
// `scale(unit)`; `article`, `noun` and `examples` word the error.
template <class Scale>
double parse_with_unit(std::string_view text, std::string_view what, std::string_view article,
                       std::string_view noun, std::string_view examples, Scale&& scale) {
  const std::string_view s = trim(text);
  double value = 0;
  // from_chars takes no leading '+'; users type "+90deg".
  const std::size_t skip = !s.empty() && s.front() == '+' ? 1 : 0;
  const auto [end, ec] = std::from_chars(s.data() + skip, s.data() + s.size(), value);
  if (ec != std::errc() || end == s.data() + skip)
    fail(what, ": '", text, "' is not ", article, " ", noun,
         ": expected a number with an optional unit (", examples, ")");
  const std::string_view unit = trim(std::string_view(end, std::size_t(s.data() + s.size() - end)));
  const double result = value * (unit.empty() ? 1.0 : scale(unit));
  if (!std::isfinite(result)) fail(what, ": '", text, "' is not a finite ", noun);
  return result;
}

}  // namespace

double unit_scale_m(std::string_view unit, std::string_view what) {
  if (unit == "mm") return 0.001;
  if (unit == "cm") return 0.01;
  if (unit == "m") return 1.0;
  fail(what, ": unknown length unit '", unit, "': expected mm, cm or m");
}

double parse_length_m(std::string_view text, std::string_view what) {
  return parse_with_unit(text, what, "a", "length", "5cm, 50mm, 0.05 = 0.05 m",
                         [&](std::string_view u) { return unit_scale_m(u, what); });
}

double unit_scale_rad(std::string_view unit, std::string_view what) {
  if (unit == "rad") return 1.0;
  if (unit == "deg" || unit == "\xC2\xB0") return std::numbers::pi / 180.0;  // also U+00B0 '°'
  fail(what, ": unknown angle unit '", unit, "': expected deg or rad");
}

double parse_angle_rad(std::string_view text, std::string_view what) {
  return parse_with_unit(text, what, "an", "angle", "90deg, 1.5708 = 1.5708 rad",
                         [&](std::string_view u) { return unit_scale_rad(u, what); });
}

}  // namespace floorcast::core
