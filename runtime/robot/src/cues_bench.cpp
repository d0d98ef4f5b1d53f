// The cost the cues helper's parts add to the robot's cycle (docs/performance.md): one
// TelemetryCsv row (a formatted print into the buffer, a write(2) every 4 KiB), and
// Jukebox::play() (a queue push and a wake-up; the spawn is on the Jukebox's thread).
#include <benchmark/benchmark.h>
#include <unistd.h>

#include <chrono>
#include <filesystem>
#include <thread>

#include "floorcast/robot/jukebox.hpp"
#include "floorcast/robot/telemetry_csv.hpp"

namespace {

namespace fs = std::filesystem;

// 10 Hz cycles with realistic stage times; the file lives in the system's temp directory.
void BM_TelemetryCsvCycle(benchmark::State& state) {
  const fs::path dir =
      fs::temp_directory_path() / ("floorcast-bench-" + std::to_string(::getpid()));
  fs::create_directories(dir);
  {
    floorcast::robot::TelemetryCsv csv(dir / "run.csv");
    double t = 0;
    for (auto _ : state) {
      csv.cycle(t, {0.412, 1.873, 6.95, 0.611, 9.912}, true, true, 3);
      t += 0.1;
    }
    state.SetItemsProcessed(state.iterations());
  }
  fs::remove_all(dir);
}
BENCHMARK(BM_TelemetryCsvCycle);

// What play() costs the loop: queueing the cue for the Jukebox's thread, which spawns the
// player (/bin/true standing in for espeak-ng). Each iteration waits, untimed, until the
// player has run and been reaped, so every play() finds the Jukebox idle.
void BM_JukeboxPlaySpawn(benchmark::State& state) {
  const fs::path dir =
      fs::temp_directory_path() / ("floorcast-bench-j-" + std::to_string(::getpid()));
  fs::create_directories(dir);
  fs::create_symlink("/bin/true", dir / "espeak-ng");
  {
    floorcast::robot::JukeboxOptions o;
    o.search_path = dir.string();
    o.log = [](std::string_view) {};
    floorcast::robot::Jukebox j(o);
    for (auto _ : state) {
      const auto t0 = std::chrono::steady_clock::now();
      j.play(floorcast::robot::Cue::start, "starting");
      state.SetIterationTime(
          std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count());
      while (!j.idle()) std::this_thread::sleep_for(std::chrono::microseconds(100));
    }
  }
  fs::remove_all(dir);
}
BENCHMARK(BM_JukeboxPlaySpawn)->UseManualTime();

}  // namespace

BENCHMARK_MAIN();
