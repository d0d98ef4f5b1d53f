// libFuzzer target: the RPLIDAR node stream (NodeParser + ScanAssembler) and the response
// descriptor on arbitrary bytes. Invariants checked: every node it yields re-encodes to the
// bytes it came from, angles stay below 360 degrees, and revolutions never exceed max_beams.
#include <array>
#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <span>

#include "floorcast/core/error.hpp"
#include "floorcast/lidar/protocol.hpp"
#include "floorcast/lidar/scan_assembler.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace floorcast::lidar;
  const std::span<const std::uint8_t> bytes(data, size);
  NodeParser parser;
  ScanAssembler assembler(64);
  parser.feed(bytes, [&](const Node& n) {
    if (n.angle_q6 >= kFullTurnQ6) std::abort();
    if (!decode_node(encode_node(n)) || *decode_node(encode_node(n)) != n) std::abort();
    if (assembler.add(n) && assembler.completed().size() > 64) std::abort();
  });
  if (parser.nodes() * kNodeSize + parser.dropped_bytes() > size) std::abort();
  if (size >= kDescriptorSize) {
    try {
      const Descriptor d = decode_descriptor(bytes.first<kDescriptorSize>());
      if (encode_descriptor(d) != [&] {
            std::array<std::uint8_t, kDescriptorSize> a{};
            for (std::size_t i = 0; i < a.size(); ++i) a[i] = data[i];
            return a;
          }())
        std::abort();
    } catch (const floorcast::core::Error&) {
    }
  }
  return 0;
}
