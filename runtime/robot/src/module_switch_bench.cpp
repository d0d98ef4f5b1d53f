// The module switch at a door (ModuleTables::carry_to, issue 12: <= 5 ms): the current cloud
// carried into the prepared next module. On the campus tables when `make floors` has built them
// ($FLOORCAST_FLOORS, else the build tree's floors/: modules 0 and 1, mapped as `floorcast run`
// maps them), else on two synthetic tables.
// docs/performance.md#module-switch.
#include <benchmark/benchmark.h>

#include <cstdlib>
#include <filesystem>
#include <memory>

#include "floorcast/mcl_testing/test_table.hpp"
#include "floorcast/replay_testing/table_file.hpp"
#include "floorcast/robot/module_tables.hpp"
#include "floorcast/testing/testing.hpp"

namespace fc = floorcast;

namespace {

struct Tables {
  fc::testing::TempDir dir;  // synthetic tables only
  fc::robot::ModuleTables::PathOf path_of;
  bool campus = false;
};

Tables& tables() {
  static std::unique_ptr<Tables> made = [] {
    auto made_here = std::make_unique<Tables>();
    Tables& out = *made_here;
    const char* env = std::getenv("FLOORCAST_FLOORS");  // as nav_testing::campus_floors
    const std::filesystem::path campus = env ? env : FLOORCAST_FLOORS_DIR;
    if (std::filesystem::exists(campus / "00" / "rays.h5") &&
        std::filesystem::exists(campus / "01" / "rays.h5")) {
      out.path_of = fc::robot::ModuleTables::floors_layout(campus);
      out.campus = true;
    } else {
      fc::mcl::testing::SyntheticGrid g(200, 300, 0.05);
      g.border();
      const fc::mcl::testing::InMemoryTable table(g, 360, 12.0);
      for (const char* m : {"00", "01"}) {
        std::filesystem::create_directories(out.dir / m);
        fc::replay::testing::write_table_file(out.dir / m / "rays.h5", table);
      }
      out.path_of = fc::robot::ModuleTables::floors_layout(out.dir.path());
    }
    return made_here;
  }();
  return *made;
}

void BM_CarryThroughADoor(benchmark::State& state) {
  fc::mcl::MclConfig c;
  c.particles.count = int(state.range(0));
  fc::robot::ModuleTables t(tables().path_of, c);
  int at = 0;
  t.switch_to(0).localizer.filter().init_gaussian({5, 5, 0},
                                                  Eigen::Vector3d(0.01, 0.01, 0.003).asDiagonal());
  for (auto _ : state) {
    state.PauseTiming();
    const int next = 1 - at;
    t.prepare(next);
    t.switch_to(at);  // no-op; keeps the cloud
    // Wait for the background open outside the timing, as the robot drives meanwhile.
    while (!t.ready(next)) {
    }
    state.ResumeTiming();
    t.carry_to(next, {0.5, 0.0, 0.0});  // includes unmapping the table left behind
    at = next;
  }
  state.SetLabel(tables().campus ? "campus modules 0/1" : "synthetic 15 x 10 m");
}
// Each iteration waits (untimed) for a background open of the other module: a fixed count.
BENCHMARK(BM_CarryThroughADoor)
    ->Arg(500)
    ->Arg(5000)
    ->Iterations(12)
    ->Repetitions(3)
    ->ReportAggregatesOnly(true)
    ->Unit(benchmark::kMillisecond);

void BM_OpenAModule(benchmark::State& state) {
  fc::mcl::MclConfig c;
  fc::robot::ModuleTables t(tables().path_of, c);
  int m = 0;
  for (auto _ : state) {
    t.switch_to(m);  // maps the table, builds its filter, unmaps the other
    m = 1 - m;
  }
  state.SetLabel(tables().campus ? "campus modules 0/1" : "synthetic 15 x 10 m");
}
BENCHMARK(BM_OpenAModule)->Iterations(6)->Unit(benchmark::kMillisecond);

}  // namespace

BENCHMARK_MAIN();
