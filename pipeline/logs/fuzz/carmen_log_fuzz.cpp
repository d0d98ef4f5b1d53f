// libFuzzer target: the CARMEN log reader (logs::read_carmen) on arbitrary text. It must refuse
// with floorcast::core::Error or return a log whose scans hold no more readings than the text
// has fields; any other exception, crash or sanitizer report is a defect.
#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <sstream>
#include <string>

#include "floorcast/core/error.hpp"
#include "floorcast/logs/log.hpp"
#include "fuzz_files.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace floorcast;
  std::istringstream in{std::string(fuzz::as_text(data, size))};
  try {
    const logs::Log log = logs::read_carmen(in, "fuzz.log");
    std::size_t readings = 0;
    for (const auto& s : log.scans) readings += s.ranges.size();
    // Every reading is a field of its own (at least 2 bytes with its separator).
    if (readings > size / 2 + 1) std::abort();
  } catch (const core::Error&) {
  }
  return 0;
}
