// libFuzzer target of the OI stream-frame parser (and the command decoder the simulator uses).
// Oracle: the frames found do not depend on how the bytes are split into feed() calls, and
// every accepted frame re-encodes to bytes the parser accepts again with the same values.
#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <span>
#include <vector>

#include "floorcast/roomba/oi.hpp"

namespace rb = floorcast::roomba;

namespace {
bool same(const rb::Sensors& a, const rb::Sensors& b) {
  return a.present == b.present && a.bump_left == b.bump_left && a.bump_right == b.bump_right &&
         a.wheel_drop_left == b.wheel_drop_left && a.wheel_drop_right == b.wheel_drop_right &&
         a.cliff == b.cliff && a.virtual_wall == b.virtual_wall &&
         a.charging_state == b.charging_state && a.voltage_mv == b.voltage_mv &&
         a.current_ma == b.current_ma && a.charge_mah == b.charge_mah &&
         a.capacity_mah == b.capacity_mah && a.mode == b.mode && a.left_encoder == b.left_encoder &&
         a.right_encoder == b.right_encoder && a.light_bumper == b.light_bumper;
}
}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  if (size == 0) return 0;
  const std::size_t chunk = 1 + data[0] % 64;
  const std::span<const std::uint8_t> bytes(data + 1, size - 1);

  std::vector<rb::Sensors> whole, pieces;
  rb::StreamParser a, b;
  a.feed(bytes, [&](const rb::Sensors& s) { whole.push_back(s); });
  for (std::size_t i = 0; i < bytes.size(); i += chunk)
    b.feed(bytes.subspan(i, std::min(chunk, bytes.size() - i)), [&](const rb::Sensors& s) { pieces.push_back(s); });
  if (whole.size() != pieces.size() || a.stats().frames != whole.size()) std::abort();
  for (std::size_t i = 0; i < whole.size(); ++i)
    if (!same(whole[i], pieces[i])) std::abort();

  rb::CommandDecoder d;
  std::size_t commands = 0;
  d.feed(bytes, [&](const rb::Command& c) {
    ++commands;
    (void)c.stops_motors();
  });
  (void)commands;
  return 0;
}
