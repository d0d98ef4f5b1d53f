// `map-tools from-log`: a log's scans rendered at its reference poses into grid.h5 (+ preview),
// so a real log yields its own map. The renderer is floorcast::logs::render_scans (runtime/logs);
// this file only parses options and writes the artifacts.
#include <filesystem>
#include <iostream>
#include <memory>
#include <sstream>

#include "commands.hpp"
#include "floorcast/artifacts/occupancy_grid.hpp"
#include "floorcast/core/atomic_file.hpp"
#include "floorcast/core/error.hpp"
#include "floorcast/core/sha256.hpp"
#include "floorcast/core/units.hpp"
#include "floorcast/core/version.hpp"
#include "floorcast/logs/log.hpp"
#include "floorcast/logs/render.hpp"
#include "floorcast/maptools/plan_grid.hpp"

namespace floorcast {
namespace {

struct FromLogArgs {
  std::string log, out, res = "0.05", max_range = "81.83", margin = "0.5", mount;
  double occupied_ratio = 0.25;
  int module = -1;
};

Pose2 parse_mount(const std::string& text) {
  std::stringstream ss(text);
  std::string part;
  double v[3];
  int n = 0;
  while (std::getline(ss, part, ',')) {
    if (n == 3) break;
    try {
      std::size_t used = 0;
      v[n] = std::stod(part, &used);
      if (used != part.size()) throw std::invalid_argument(part);
    } catch (const std::exception&) {
      fail("--mount: '", part, "' is not a number");
    }
    ++n;
  }
  if (n != 3 || std::getline(ss, part)) fail("--mount '", text, "': expected x,y,yaw (m, m, rad)");
  return {v[0], v[1], v[2]};
}

}  // namespace

void add_from_log_command(CLI::App& app) {
  auto* cmd = app.add_subcommand(
      "from-log", "a log's scans at its reference poses -> DIR/grid.h5 + preview.png");
  auto a = std::make_shared<FromLogArgs>();
  cmd->add_option("LOG", a->log, "CARMEN or floorcast log with reference poses (.gz accepted)")->required();
  cmd->add_option("--out", a->out, "output directory")->required();
  cmd->add_option("--res", a->res, "cell size (5cm, 0.05)")->capture_default_str();
  cmd->add_option("--max-range", a->max_range, "readings at or beyond this are no-returns")->capture_default_str();
  cmd->add_option("--margin", a->margin, "unknown border around the scanned area")->capture_default_str();
  cmd->add_option("--occupied-ratio", a->occupied_ratio,
                  "occupied when hits >= ratio * (hits + pass-throughs)")->capture_default_str();
  cmd->add_option("--mount", a->mount, "LIDAR pose on the robot x,y,yaw (m, m, rad)");
  cmd->add_option("--module", a->module, "building module id to record");
  cmd->callback([a] {
    logs::RenderOptions o;
    o.resolution_m = parse_length_m(a->res, "--res");
    o.max_range_m = parse_length_m(a->max_range, "--max-range");
    o.margin_m = parse_length_m(a->margin, "--margin");
    o.occupied_ratio = a->occupied_ratio;
    if (!a->mount.empty()) o.mount = parse_mount(a->mount);
    const logs::Log log = logs::read_log_file(a->log, o.max_range_m);
    const logs::RenderedGrid r = logs::render_scans(log, o);
    const OccupancyGrid grid(r.geometry, r.cells);
    const std::filesystem::path dir = a->out;
    std::filesystem::create_directories(dir);
    GridProvenance p;
    p.source = a->log;
    p.source_sha256 = sha256_file(a->log);
    p.generator = std::string("map-tools from-log ") + kVersion;
    p.module = a->module;
    write_grid_file(dir / "grid.h5", grid, p);
    write_file_atomically(dir / "preview.png", render_grid_preview(grid, {}, std::nullopt));
    std::cout << "from-log: " << r.scans_used << " scans, " << r.beams_used << " beams -> "
              << grid.geometry().rows() << " x " << grid.geometry().cols() << " cells at "
              << grid.geometry().resolution_m() << " m (" << grid.count(Cell::Free) << " free, "
              << grid.count(Cell::Occupied) << " occupied) -> " << (dir / "grid.h5").string() << "\n";
  });
}

}  // namespace floorcast
