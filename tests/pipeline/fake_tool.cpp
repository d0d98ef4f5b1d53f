// A stand-in for map-tools and raycast-gen in the tests of pipeline/floors.mk: same command
// lines, tiny but valid artifacts, and a log of every invocation, so that the make logic
// (incremental rebuilds, failure isolation, the summary) is tested on its own, fast, and
// independently of how the real tools evolve. The real tools run end to end in
// floors_e2e_test.sh.
//   fake-tool grid|polygons --building B --module N --out DIR     (as map-tools)
//   fake-tool --grid G --res R --angles A --max-range M [--encoding E] --out FILE  (as raycast-gen)
// Environment: FLOORCAST_FAKE_LOG (append "step module-or-file" per call). A print that is not
// a PNG fails like a corrupt print would.
#include <cstdlib>
#include <fstream>
#include <iostream>
#include <map>
#include <string>

#include "floorcast/artifacts/navmesh.hpp"
#include "floorcast/artifacts/occupancy_grid.hpp"
#include "floorcast/artifacts/ray_table.hpp"
#include "floorcast/core/error.hpp"
#include "floorcast/core/units.hpp"
#include "floorcast/manifest/building.hpp"

namespace {

using namespace floorcast;

std::map<std::string, std::string> options(int argc, char** argv, int first) {
  std::map<std::string, std::string> o;
  for (int i = first; i + 1 < argc; i += 2) o[argv[i]] = argv[i + 1];
  return o;
}

void log_call(const std::string& what) {
  if (const char* p = std::getenv("FLOORCAST_FAKE_LOG"))
    std::ofstream(p, std::ios::app) << what << "\n";
}

artifacts::OccupancyGrid small_grid() {
  // 8 x 10 cells at 5 cm: a free room inside a one-cell wall.
  artifacts::OccupancyGrid g(core::GridGeometry(8, 10, 0.05), artifacts::Cell::Free);
  for (int r = 0; r < 8; ++r) {
    for (int c = 0; c < 10; ++c) {
      if (r == 0 || c == 0 || r == 7 || c == 9) g.set({r, c}, artifacts::Cell::Occupied);
    }
  }
  return g;
}

int map_tools(const std::string& step, std::map<std::string, std::string> o) {
  const manifest::Building b = manifest::load_building(o.at("--building"));
  const int id = std::stoi(o.at("--module"));
  const manifest::ModuleSpec& m = b.module(id);
  std::ifstream plan(m.plan, std::ios::binary);
  char magic[8] = {};
  plan.read(magic, 8);
  if (std::string(magic, 8) != "\x89PNG\r\n\x1a\n")
    core::fail(m.plan.string(), ": not a PNG image");
  const std::filesystem::path out = o.at("--out");
  std::filesystem::create_directories(out);
  log_call(step + " " + std::to_string(id));
  if (step == "grid") {
    artifacts::write_grid_file(out / "grid.h5", small_grid(),
                               {m.plan.string(), "", "fake-tool", id});
    return 0;
  }
  artifacts::NavMesh n;
  n.module = id;
  n.robot_radius_m = b.robot_radius_m;
  const artifacts::Ring square{{0.1, 0.1}, {0.4, 0.1}, {0.4, 0.3}, {0.1, 0.3}};
  n.free_space = {{square, {}}};
  n.eroded = n.free_space;
  n.vertices = square;
  n.triangles = {{0, 1, 2}, {0, 2, 3}};
  n.adjacency = {{-1, -1, 1}, {0, -1, -1}};
  n.portals = b.portals_of(id);
  artifacts::write_navmesh_file(out / "navmesh.h5", n,
                                {m.walls ? m.walls->string() : "", "", "fake-tool"});
  return 0;
}

int raycast(std::map<std::string, std::string> o) {
  const artifacts::GridFile g = artifacts::read_grid_file(o.at("--grid"));
  artifacts::RayTableMeta meta;
  meta.geometry = g.grid.geometry();
  meta.angles = core::AngleBins(std::stoi(o.at("--angles")));
  meta.max_range_m = core::parse_length_m(o.at("--max-range"), "--max-range");
  if (o.count("--encoding") && o["--encoding"] == "uint8") {
    meta.encoding = artifacts::RangeEncoding::U8;
    meta.range_scale_m = meta.geometry.resolution_m();
  }
  meta.grid_sha256 = g.grid.content_sha256();
  meta.generator = "fake-tool";
  std::vector<std::uint8_t> mask(meta.geometry.cell_count());
  for (std::size_t i = 0; i < mask.size(); ++i) mask[i] = g.grid.cells()[i] == 0 ? 1 : 0;
  artifacts::RayTableWriter w(o.at("--out"), meta, mask);
  std::vector<std::uint8_t> bytes(meta.table_bytes(), 0);
  w.write_rows(0, meta.geometry.rows(), bytes.data());
  w.commit();
  log_call("rays " + o.at("--grid"));
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  try {
    if (argc < 2) floorcast::core::fail("usage: fake-tool grid|polygons ... | --grid ...");
    const std::string first = argv[1];
    if (first == "grid" || first == "polygons") return map_tools(first, options(argc, argv, 2));
    if (first == "--grid") return raycast(options(argc, argv, 1));
    floorcast::core::fail("unknown command ", first);
  } catch (const std::exception& e) {
    std::cerr << "fake-tool: " << e.what() << "\n";
    return 1;
  }
}
