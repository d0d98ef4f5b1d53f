// libFuzzer target: the building manifest reader (manifest::load_building) on arbitrary text,
// in a scratch directory that holds the sources a manifest may name (modules/0/plan.png,
// walls.csv, boundary.csv; modules/1/plan.png), so the reader gets past its file checks. What it
// accepts must answer module() and portals_of() for every module it lists. Refusals are
// floorcast::core::Error.
#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <set>

#include "floorcast/core/error.hpp"
#include "floorcast/manifest/building.hpp"
#include "fuzz_files.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace floorcast;
  static const bool sources = [] {
    for (const char* f : {"modules/0/plan.png", "modules/0/walls.csv", "modules/0/boundary.csv",
                          "modules/1/plan.png"})
      fuzz::write_scratch(f, "x");
    return true;
  }();
  (void)sources;
  const auto path = fuzz::write_scratch("building.yaml", fuzz::as_text(data, size));
  try {
    const manifest::Building b = manifest::load_building(path);
    std::set<int> ids;
    for (const auto& m : b.modules) {
      if (!ids.insert(m.id).second) std::abort();  // a module id listed twice was accepted
      if (&b.module(m.id) != &m) std::abort();
      b.portals_of(m.id);
    }
    for (const auto& p : b.portals)
      if (!ids.count(p.from.module) || !ids.count(p.to.module)) std::abort();
  } catch (const core::Error&) {
  }
  return 0;
}
