// `map-tools layers` as a library call.
#include <cctype>
#include <cstdio>

#include "floorcast/core/atomic_file.hpp"
#include "floorcast/core/error.hpp"
#include "floorcast/core/file_io.hpp"
#include "floorcast/core/limits.hpp"
#include "floorcast/maptools/dxf.hpp"
#include "floorcast/maptools/dxf_maps.hpp"
#include "floorcast/maptools/ink.hpp"
#include "floorcast/maptools/jobs.hpp"

namespace floorcast::maptools {
namespace {

bool has_extension(const std::filesystem::path& p, const char* ext) {
  std::string e = p.extension().string();
  for (char& c : e) c = char(std::tolower(static_cast<unsigned char>(c)));
  return e == ext;
}

}  // namespace

std::string run_layers_job(const LayersJob& job) {
  core::limits::kCellSize.check(job.pixel_size_m, "pixel size (--pixel-size)");
  if (has_extension(job.plan, ".dxf")) return run_dxf_layers_job(job.plan, job.unit_m, job.out_dir);
  std::optional<std::filesystem::path> sheet_path;
  if (job.out_dir) {
    sheet_path = *job.out_dir / "layers.png";
    core::refuse_output_over_input(*sheet_path, "--out", {job.plan});
  }
  std::string sheet;
  const PrintLayers pl = analyse_print_layers(job.plan, job.pixel_size_m, job.tolerance,
                                              job.out_dir ? &sheet : nullptr);
  std::string s = core::str_cat("map-tools layers: ", job.plan.filename().string(), " ", pl.width,
                                "x", pl.height, " px, ", pl.layers.size(), " inks on ",
                                pl.ink_pixels, " ink pixels\n");
  for (const InkLayer& l : pl.layers) {
    char line[160];
    std::snprintf(line, sizeof line, "  %s  %5.1f %%  %-10s  ", l.colour.hex().c_str(),
                  100 * l.share, to_string(l.guess));
    s += line + l.reason() + "\n";
  }
  bool walls = false;
  for (const InkLayer& l : pl.layers) walls = walls || l.guess == LayerGuess::Walls;
  if (walls)
    s += core::str_cat("  walls for --ink auto: ", pl.walls(job.plan.string()).colour.hex(), "\n");
  else
    s += "  no ink looks like walls: --ink auto would fail; pick the colour with --ink #rrggbb\n";
  if (sheet_path) {
    std::error_code ec;
    std::filesystem::create_directories(*job.out_dir, ec);
    if (ec)
      core::fail(job.out_dir->string(), ": cannot create the output directory: ", ec.message());
    core::write_file_atomically(*sheet_path, sheet);
    s += core::str_cat("  contact sheet -> ", sheet_path->string(), "\n");
  }
  return s;
}

}  // namespace floorcast::maptools
