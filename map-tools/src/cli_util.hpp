#pragma once
// Internal: map-tools' option helpers over floorcast/core/parse.hpp and units.hpp (the one unit
// convention of every tool, docs/conventions.md).
#include <initializer_list>
#include <new>
#include <opencv2/core.hpp>
#include <string>

#include "floorcast/core/error.hpp"
#include "floorcast/core/geometry.hpp"
#include "floorcast/core/parse.hpp"
#include "floorcast/core/units.hpp"
#include "floorcast/manifest/building.hpp"

namespace floorcast::maptools::cli {

// "x,y" in metres (each part may carry a unit: "1.5m,300cm"): core::parse_point.
inline core::Vec2 parse_length_point(const std::string& text, const std::string& what) {
  return core::parse_point(text, what);
}

// CSV units for --units: mm, cm or m (floorcast::core::unit_scale_m names the option on error).
inline manifest::LengthUnit length_unit(const std::string& text, const std::string& what) {
  const double scale = core::unit_scale_m(text, what);
  return scale == 0.001  ? manifest::LengthUnit::Millimetre
         : scale == 0.01 ? manifest::LengthUnit::Centimetre
                         : manifest::LengthUnit::Metre;
}

// Runs a command's body; what escapes the validation as a library's exception is turned into
// a message naming the command and its inputs: a bare std::bad_alloc or a raw OpenCV assertion
// tells a user nothing. (Inputs are validated first; this is the net under that.)
template <class Body>
void guarded(std::string_view command, std::initializer_list<std::string_view> inputs,
             Body&& body) {
  std::string named;
  for (std::string_view i : inputs)
    if (!i.empty()) named += core::str_cat(named.empty() ? "" : ", ", i);
  if (named.empty()) named = "(no input)";
  try {
    body();
  } catch (const cv::Exception& e) {
    core::fail(command, " ", named, ": image processing failed in ", e.func, " (OpenCV: ", e.err,
               "): the image or an option (--pixel-size, --res, --gap-close, --speck) is outside "
               "what the step supports");
  } catch (const std::bad_alloc&) {
    core::fail(command, " ", named,
               ": out of memory: the input or an option asks for more than this machine has "
               "(docs/reliability.md lists the limits)");
  } catch (const std::length_error&) {
    core::fail(command, " ", named, ": an input or option asks for a buffer larger than possible");
  }
}

}  // namespace floorcast::maptools::cli
