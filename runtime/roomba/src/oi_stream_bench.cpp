// BM_OiStreamParse: the OI stream-frame parser on the driver's frames (15 packets, 39 bytes per
// frame, 1 in 50 with a bad checksum), fed in 64-byte reads as they come off the port.
// Target (issue 10): >= 100x the line rate of 115200 baud 8N1 (11.52 kB/s), i.e. 1.15 MB/s.
#include <benchmark/benchmark.h>

#include <random>

#include "floorcast/roomba/oi.hpp"

namespace rb = floorcast::roomba;

static void BM_OiStreamParse(benchmark::State& state) {
  std::vector<std::uint8_t> bytes;
  std::mt19937 rng(7);
  rb::Sensors s;
  s.mode = rb::Mode::safe;
  for (int i = 0; i < 2000; ++i) {
    s.left_encoder = std::uint16_t(i * 7);
    s.right_encoder = std::uint16_t(i * 9);
    s.voltage_mv = std::uint16_t(15000 + rng() % 1000);
    auto f = rb::encode_stream_frame(rb::kRuntimePackets, s);
    if (i % 50 == 49) f.back() ^= 1;
    bytes.insert(bytes.end(), f.begin(), f.end());
  }
  const std::size_t chunk = std::size_t(state.range(0));
  std::uint64_t frames = 0;
  for (auto _ : state) {
    rb::StreamParser p;
    p.expect_payload_length(36);
    for (std::size_t i = 0; i < bytes.size(); i += chunk)
      p.feed(std::span(bytes).subspan(i, std::min(chunk, bytes.size() - i)),
             [&](const rb::Sensors& f) { frames += f.left_encoder & 1u; });
    benchmark::DoNotOptimize(frames);
  }
  state.SetBytesProcessed(std::int64_t(state.iterations() * bytes.size()));
}
BENCHMARK(BM_OiStreamParse)->Arg(1)->Arg(64)->Arg(256);

BENCHMARK_MAIN();
