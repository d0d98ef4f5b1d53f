#pragma once
// Internal: the ring-fitting options `polygons` and `fit` share (floorcast/maptools/rings.hpp).
#include <CLI/CLI.hpp>
#include <string>

#include "floorcast/core/units.hpp"
#include "floorcast/maptools/rings.hpp"

namespace floorcast::maptools::cli {

struct FitArgs {
  std::string units, spacing, tolerance;
};

inline void add_fit_options(CLI::App* cmd, FitArgs& a) {
  cmd->add_option("--units", a.units, "CSV units: mm, cm, m (default m, or building.yaml)");
  cmd->add_option("--spacing", a.spacing, "largest node spacing on fitted arcs (default 0.1 m)");
  cmd->add_option("--tolerance", a.tolerance, "largest deviation from the curve (default 0.01 m)");
}

inline FitOptions fit_options(const FitArgs& a) {
  FitOptions f;
  if (!a.spacing.empty()) f.spacing_m = core::parse_length_m(a.spacing, "--spacing");
  if (!a.tolerance.empty()) f.tolerance_m = core::parse_length_m(a.tolerance, "--tolerance");
  f.validate();
  return f;
}

}  // namespace floorcast::maptools::cli
