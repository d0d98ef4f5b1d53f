#pragma once
// The Roomba driver's configuration file (docs/hardware.md "Configuration"): the model's
// constants (calibratable: counts per revolution, wheel diameter, wheel base), the serial line,
// the OI mode, the speed and acceleration limits and the driver's timeouts. Every key is
// optional (the defaults are the 500/600 series'); an unknown key, a value of the wrong type
// or one outside its range is refused naming the file, the line and the key.
#include <filesystem>
#include <string_view>

#include "floorcast/roomba/driver.hpp"

namespace floorcast::roomba {

struct RoombaConfig {
  DriverConfig driver;
  int baud = 115200;  // 115200 (500/600 series) or 57600 (400 series)
};

// `text` holds a YAML mapping with an optional top-level `roomba:` section; `source` names it
// in errors.
RoombaConfig parse_roomba_config(std::string_view text, std::string_view source);
RoombaConfig load_roomba_config(const std::filesystem::path& path);

}  // namespace floorcast::roomba
