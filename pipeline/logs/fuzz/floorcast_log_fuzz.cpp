// libFuzzer target: floorcast's own log format (logs::read_floorcast_log) on arbitrary text,
// and read_log_file's gzip path when the input starts with the gzip magic. What the reader
// accepts the writer must write and the reader read back with the same record counts (the
// format's round trip, docs/log-format.md); refusals are floorcast::core::Error.
#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <sstream>
#include <string>

#include "floorcast/core/error.hpp"
#include "floorcast/logs/log.hpp"
#include "fuzz_files.hpp"

namespace {

bool same_counts(const floorcast::logs::Log& a, const floorcast::logs::Log& b) {
  return a.odometry.size() == b.odometry.size() && a.scans.size() == b.scans.size() &&
         a.hazards.size() == b.hazards.size() && a.estimates.size() == b.estimates.size() &&
         a.commands.size() == b.commands.size() && a.modules.size() == b.modules.size();
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace floorcast;
  const std::string_view bytes = fuzz::as_text(data, size);
  if (size >= 2 && data[0] == 0x1f && data[1] == 0x8b) {
    try {
      logs::read_log_file(fuzz::write_scratch("log.gz", bytes));
    } catch (const core::Error&) {
    }
    return 0;
  }
  std::istringstream in{std::string(bytes)};
  logs::Log log;
  try {
    log = logs::read_floorcast_log(in, "fuzz.log");
  } catch (const core::Error&) {
    return 0;
  }
  std::ostringstream out;
  logs::write_floorcast_log(out, log);
  std::istringstream again(out.str());
  try {
    if (!same_counts(log, logs::read_floorcast_log(again, "rewritten.log"))) std::abort();
  } catch (const core::Error& e) {
    // What the reader accepted, its own writer wrote in a form the reader refuses.
    std::fprintf(stderr, "round trip refused: %s\n", e.what());
    std::abort();
  }
  return 0;
}
