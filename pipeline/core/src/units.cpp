#include "floorcast/core/units.hpp"

#include <charconv>
#include <cmath>
#include <numbers>
#include <optional>
#include <string>

#include "floorcast/core/error.hpp"

namespace floorcast::core {
namespace {

std::string_view trim(std::string_view s) {
  while (!s.empty() && (s.front() == ' ' || s.front() == '\t')) s.remove_prefix(1);
  while (!s.empty() && (s.back() == ' ' || s.back() == '\t')) s.remove_suffix(1);
  return s;
}

// A number and the unit text after it (spaces around either allowed; the unit may be empty),
// or nothing when `text` does not start with a number.
struct NumberAndUnit {
  double value;
  std::string_view unit;
};
std::optional<NumberAndUnit> split_number(std::string_view text) {
  const std::string_view s = trim(text);
  double value = 0;
  // from_chars takes no leading '+'; users type "+90deg".
  const std::size_t skip = !s.empty() && s.front() == '+' ? 1 : 0;
  const auto [end, ec] = std::from_chars(s.data() + skip, s.data() + s.size(), value);
  if (ec != std::errc() || end == s.data() + skip) return std::nullopt;
  return NumberAndUnit{value, trim(std::string_view(end, std::size_t(s.data() + s.size() - end)))};
}

// A finite number followed by an optional unit (spaces between allowed), scaled by
// `scale(unit)`; `article`, `noun` and `examples` word the error.
template <class Scale>
double parse_with_unit(std::string_view text, std::string_view what, std::string_view article,
                       std::string_view noun, std::string_view examples, Scale&& scale) {
  const std::optional<NumberAndUnit> n = split_number(text);
  if (!n)
    fail(what, ": '", text, "' is not ", article, " ", noun,
         ": expected a number with an optional unit (", examples, ")");
  const double result = n->value * (n->unit.empty() ? 1.0 : scale(n->unit));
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

namespace {

enum class Kind { length, angle, duration, speed, turn_rate };

struct UnitDef {
  std::string_view name;
  Kind kind;
  double scale;  // in the kind's SI unit (m, rad, s, m/s, rad/s)
};

constexpr double kRadPerDeg = std::numbers::pi / 180.0;
constexpr UnitDef kUnits[] = {
    {"mm", Kind::length, 0.001},      {"cm", Kind::length, 0.01},
    {"m", Kind::length, 1.0},         {"rad", Kind::angle, 1.0},
    {"deg", Kind::angle, kRadPerDeg}, {"\xC2\xB0", Kind::angle, kRadPerDeg},
    {"ms", Kind::duration, 0.001},    {"s", Kind::duration, 1.0},
    {"mm/s", Kind::speed, 0.001},     {"cm/s", Kind::speed, 0.01},
    {"m/s", Kind::speed, 1.0},        {"deg/s", Kind::turn_rate, kRadPerDeg},
    {"rad/s", Kind::turn_rate, 1.0},
};

const UnitDef* find_unit(std::string_view name) {
  for (const UnitDef& u : kUnits)
    if (u.name == name) return &u;
  return nullptr;
}

std::string_view kind_name(Kind k) {
  switch (k) {
    case Kind::length:
      return "a length";
    case Kind::angle:
      return "an angle";
    case Kind::duration:
      return "a duration";
    case Kind::speed:
      return "a speed";
    case Kind::turn_rate:
      return "a turn rate";
  }
  return "a quantity";
}

std::string units_of(Kind k) {
  std::string s;
  for (const UnitDef& u : kUnits)
    if (u.kind == k && u.name != "\xC2\xB0") s += (s.empty() ? "" : ", ") + std::string(u.name);
  return s;
}

}  // namespace

std::string_view unit_of_key(std::string_view key) {
  // A rate per metre (lambda_short_per_m) ends in _m but is not a length.
  if (key.ends_with("_per_m")) return "";
  if (key.ends_with("_radps")) return "rad/s";
  if (key.ends_with("_mps")) return "m/s";
  if (key.ends_with("_deg")) return "deg";
  if (key.ends_with("_rad")) return "rad";
  if (key.ends_with("_m")) return "m";
  if (key.ends_with("_s")) return "s";
  return "";
}

double parse_in_unit(std::string_view text, std::string_view key_unit, std::string_view what) {
  const UnitDef* key = find_unit(key_unit);
  const std::optional<NumberAndUnit> n = split_number(text);
  if (!n)
    fail(what, ": '", text, "' is not a number",
         key ? str_cat(" (", key_unit, ", or with a unit: ", units_of(key->kind), ")")
             : std::string(key_unit.empty() ? "" : str_cat(" (", key_unit, ")")));
  const double value = n->value;
  const std::string_view unit = n->unit;
  if (!std::isfinite(value)) fail(what, ": '", text, "' is not a finite number");
  if (unit.empty()) return value;
  if (!key)
    fail(what, ": '", text, "': this key takes a bare number",
         key_unit.empty() ? std::string() : str_cat(" (", key_unit, ")"), ", without a unit");
  const UnitDef* given = find_unit(unit);
  if (!given)
    fail(what, ": '", text, "': unknown unit '", unit, "' for ", kind_name(key->kind), " (",
         units_of(key->kind), "; a bare number is in ", key_unit, ")");
  if (given->kind != key->kind)
    fail(what, ": '", text, "' is ", kind_name(given->kind), ", but the key is ",
         kind_name(key->kind), " in ", key_unit, " (a bare number, or ", units_of(key->kind), ")");
  const double result = value * given->scale / key->scale;
  if (!std::isfinite(result)) fail(what, ": '", text, "' is not finite in ", key_unit);
  return result;
}

}  // namespace floorcast::core
