// BM_RplidarNodeParse: the node stream decoder against the serial line rate (115200 baud 8N1 =
// 11520 bytes/s; the issue asks for >= 100x on one core). BM_UdpScanLatency: one 360-beam
// revolution from send_to() on loopback until UdpScanReceiver::next() hands it out, p50/p99.
#include <benchmark/benchmark.h>

#include <algorithm>
#include <chrono>
#include <random>
#include <vector>

#include "floorcast/lidar/protocol.hpp"
#include "floorcast/lidar/scan_assembler.hpp"
#include "floorcast/lidar/udp_receiver.hpp"
#include "floorcast/lidar/udp_scan.hpp"

namespace floorcast::lidar {
namespace {

// 20 revolutions of 360 nodes, 1 in 200 nodes broken (a byte flipped) as on a noisy line.
std::vector<std::uint8_t> node_stream() {
  std::vector<std::uint8_t> v;
  std::mt19937 rng(7);
  for (int r = 0; r < 20; ++r)
    for (int i = 0; i < 360; ++i) {
      auto b = encode_node({i == 0, 47, std::uint16_t(i * 64), std::uint16_t(4000 + i)});
      if (rng() % 200 == 0) b[1] &= 0xFE;
      v.insert(v.end(), b.begin(), b.end());
    }
  return v;
}

void BM_RplidarNodeParse(benchmark::State& state) {
  const auto bytes = node_stream();
  NodeParser parser;
  ScanAssembler assembler;
  std::uint64_t revolutions = 0;
  for (auto _ : state) {
    parser.feed(bytes, [&](const Node& n) { revolutions += assembler.add(n); });
    benchmark::DoNotOptimize(revolutions);
  }
  state.SetBytesProcessed(std::int64_t(state.iterations() * bytes.size()));
  state.counters["x_line_rate"] = benchmark::Counter(double(bytes.size()) / kLineBytesPerSecond,
                                                     benchmark::Counter::kIsIterationInvariantRate);
}
BENCHMARK(BM_RplidarNodeParse);

void BM_UdpScanLatency(benchmark::State& state) {
  io::SteadyClock clock;
  ReceiverOptions o;
  o.bind = io::UdpEndpoint::loopback(0);
  UdpScanReceiver rx(clock, o);
  io::UdpSocket tx;
  io::Scan scan(360), out(4096);
  for (int i = 0; i < 360; ++i) scan.push(float(i) * 0.0174f - 3.1f, 2.0f, 47);
  std::array<std::uint8_t, kMaxDatagramSize> buf{};
  std::vector<double> us;
  std::uint32_t seq = 0;
  for (auto _ : state) {
    ++seq;
    const auto t0 = std::chrono::steady_clock::now();
    encode_scan(scan, 1, seq, clock.now().time_since_epoch().count(), buf,
                [&](std::span<const std::uint8_t> d) { tx.send_to(d, rx.local()); });
    if (!rx.next(clock.now() + std::chrono::milliseconds(100), out)) state.SkipWithError("lost");
    us.push_back(
        std::chrono::duration<double, std::micro>(std::chrono::steady_clock::now() - t0).count());
  }
  std::sort(us.begin(), us.end());
  if (!us.empty()) {
    state.counters["p50_us"] = us[us.size() / 2];
    state.counters["p99_us"] = us[std::min(us.size() - 1, us.size() * 99 / 100)];
  }
}
BENCHMARK(BM_UdpScanLatency)->Iterations(5000);

}  // namespace
}  // namespace floorcast::lidar

BENCHMARK_MAIN();
