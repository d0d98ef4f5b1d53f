#include "floorcast/core/limits.hpp"

#include <cmath>
#include <string>

#include "floorcast/core/error.hpp"

namespace floorcast::core {
namespace {

// The unit slips users make: metre-valued inputs as if meant in mm or cm (too large by 1000 or
// 100) or in km (too small); radian-valued ones typed in degrees (a heading of -20). Returns ""
// when none makes the value plausible.
std::string likely_slip(const Quantity& q, double value) {
  if (value == 0.0) return {};
  if (q.unit == "rad") {
    const double v = value * 3.14159265358979323846 / 180.0;
    if (v >= q.min && v <= q.max)
      return str_cat(" (was it given in degrees? write ", value, "deg = ", v, " rad)");
    return {};
  }
  if (q.unit != "m") return {};
  struct Slip {
    double to_m;
    std::string_view unit;
    std::string_view word;
  };
  constexpr Slip slips[] = {
      {1e-3, "mm", "millimetres"}, {1e-2, "cm", "centimetres"}, {1e3, "km", "kilometres"}};
  for (const Slip& s : slips) {
    const double v = value * s.to_m;
    if (v >= q.min && v <= q.max)
      return str_cat(" (was it given in ", s.word, "? ", value, " ", s.unit, " = ", v, " m)");
  }
  return {};
}

}  // namespace

bool Quantity::contains(double value) const {
  if (!std::isfinite(value)) return false;
  if (zero_allowed && value == 0.0) return true;
  return value >= min && value <= max;
}

double Quantity::check(double value, std::string_view what) const {
  if (contains(value)) return value;
  const std::string unit_suffix = unit.empty() ? std::string() : str_cat(" ", unit);
  if (!std::isfinite(value)) fail(what, ": ", value, " is not a finite ", name);
  fail(what, ": ", value, unit_suffix, " is outside the plausible ", name, " range ",
       zero_allowed ? "0 or " : "", min, " .. ", max, unit_suffix, likely_slip(*this, value));
}

}  // namespace floorcast::core
