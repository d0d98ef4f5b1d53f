#include "floorcast/core/units.hpp"

#include <charconv>
#include <cmath>
#include <string>

#include "floorcast/core/error.hpp"

namespace floorcast::core {

double unit_scale_m(std::string_view unit, std::string_view what) {
  if (unit == "mm") return 0.001;
  if (unit == "cm") return 0.01;
  if (unit == "m") return 1.0;
  fail(what, ": unknown length unit '", unit, "': expected mm, cm or m");
}

double parse_length_m(std::string_view text, std::string_view what) {
  std::string_view s = text;
  while (!s.empty() && s.front() == ' ') s.remove_prefix(1);
  while (!s.empty() && s.back() == ' ') s.remove_suffix(1);
  double value = 0;
  const auto [end, ec] = std::from_chars(s.data(), s.data() + s.size(), value);
  if (ec != std::errc() || end == s.data())
    fail(what, ": '", text,
         "' is not a length: expected a number with an optional unit (5cm, 50mm, 0.05)");
  std::string_view unit(end, std::size_t(s.data() + s.size() - end));
  while (!unit.empty() && unit.front() == ' ') unit.remove_prefix(1);
  const double scale = unit.empty() ? 1.0 : unit_scale_m(unit, what);
  const double metres = value * scale;
  if (!std::isfinite(metres)) fail(what, ": '", text, "' is not a finite length");
  return metres;
}

}  // namespace floorcast::core
