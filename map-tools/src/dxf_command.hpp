#pragma once
// Internal: the DXF branches of the subcommands (dxf_command.cpp). `grid` and `polygons` add
// the --dxf options and hand over to run_dxf_* when --dxf is given; `layers` is its own
// subcommand (src/cli.cpp).
#include <CLI/CLI.hpp>
#include <ostream>
#include <string>
#include <vector>

#include "fit_options.hpp"

namespace floorcast::maptools::cli {

struct DxfArgs {
  std::string dxf, tolerance;
  std::vector<std::string> layers, free_layers;
};

// --dxf, --layers, --free-layers (and --tolerance for grid, whose other options have none).
void add_dxf_options(CLI::App* cmd, DxfArgs& a, bool grid);

// The summary lines; the options are the subcommand's own (units: the drawing's, overriding
// $INSUNITS; the boundary CSV is read in them when they are mm or cm, else in metres).
std::string run_dxf_grid(const DxfArgs& a, const std::string& out, const std::string& res,
                         const std::vector<std::string>& seeds, const std::string& boundary,
                         const std::string& units, int module);
std::string run_dxf_polygons(const DxfArgs& a, const std::string& out, const FitArgs& fit,
                             const std::string& erode, const std::string& boundary,
                             const std::vector<std::string>& seeds, const std::string& grid,
                             int module);


}  // namespace floorcast::maptools::cli
