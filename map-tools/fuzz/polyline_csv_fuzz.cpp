// libFuzzer target: the polyline CSV reader (parse_polyline_csv, plain and keyed forms, unit
// suffixes, bulges) and the ring fit every polyline then goes through (fit_ring: arcs sampled,
// repairs, self-intersection check) on arbitrary text. Refusals are floorcast::core::Error;
// what is accepted holds finite points, one bulge and one line per point.
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <string_view>

#include "floorcast/core/error.hpp"
#include "floorcast/maptools/polyline_csv.hpp"
#include "floorcast/maptools/rings.hpp"
#include "fuzz_files.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace floorcast;
  if (size == 0) return 0;
  // The first byte picks the unit handling, the rest is the file.
  const std::string_view units[] = {"m", "mm", "cm"};
  const std::string_view unit = units[data[0] % 3];
  const bool explicit_unit = (data[0] & 4) != 0;
  const std::string_view text = fuzz::as_text(data + 1, size - 1);
  maptools::PolylineCsv csv;
  try {
    csv = maptools::parse_polyline_csv(text, "fuzz.csv", unit, explicit_unit);
  } catch (const core::Error&) {
    return 0;
  }
  for (const auto& pl : csv.polylines) {
    if (pl.bulges.size() != pl.points.size() || pl.lines.size() != pl.points.size()) std::abort();
    for (const auto& p : pl.points)
      if (!std::isfinite(p.x) || !std::isfinite(p.y)) std::abort();
    try {
      const maptools::NamedRing r = maptools::fit_ring(pl, maptools::FitOptions{}, "fuzz.csv");
      if (r.ring.size() < 3 || !(maptools::signed_area(r.ring) > 0)) std::abort();
    } catch (const core::Error&) {
    }
  }
  return 0;
}
