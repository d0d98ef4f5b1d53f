#pragma once
// Attribute conventions shared by every floorcast HDF5 artifact (docs/formats.md): format name
// and version, generator, and the grid geometry.
#include <string>

#include "floorcast/core/error.hpp"
#include "floorcast/core/geometry.hpp"
#include "h5.hpp"

namespace floorcast::detail {

inline void write_header(h5::File& f, const char* format, int version,
                         const std::string& generator) {
  f.set_string("format", format);
  f.set_int("format_version", version);
  f.set_string("generator", generator);
}

// Checks format name and version; a different version is stale, a different name foreign.
inline void check_header(const h5::File& f, const char* format, int version,
                         const char* rebuild_hint) {
  if (!f.has_attr("format"))
    core::fail(f.name(), ": not a floorcast artifact (no 'format' attribute); expected ", format);
  const std::string got = f.get_string("format");
  if (got != format) core::fail(f.name(), ": is a '", got, "' file, expected '", format, "'");
  const auto v = f.get_int("format_version");
  if (v != version)
    throw core::StaleArtifactError(core::str_cat(f.name(), ": format version ", v,
                                                 ", this build reads version ", version,
                                                 ": rebuild it (", rebuild_hint, ")"));
}

inline void write_geometry(h5::File& f, const core::GridGeometry& g) {
  f.set_int("rows", g.rows());
  f.set_int("cols", g.cols());
  f.set_double("resolution_m", g.resolution_m());
  f.set_doubles("origin_m", {g.origin_m().x, g.origin_m().y});
}

inline core::GridGeometry read_geometry(const h5::File& f) {
  const auto rows = f.get_int("rows");
  const auto cols = f.get_int("cols");
  if (rows < 1 || cols < 1 || rows > core::GridGeometry::kMaxSide ||
      cols > core::GridGeometry::kMaxSide)
    core::fail(f.name(), ": attributes rows/cols = ", rows, " x ", cols, " are out of range");
  const double res = f.get_double("resolution_m");
  const auto origin = f.get_doubles("origin_m", 2);
  try {
    return core::GridGeometry(int(rows), int(cols), res, {origin[0], origin[1]});
  } catch (const core::Error& e) {
    core::fail(f.name(), ": ", e.what());
  }
}

}  // namespace floorcast::detail
