#pragma once
// `floorcast lidar`: commissioning commands for the RPLIDAR (issue 10), on its serial port or
// through lidar-bridge's UDP datagrams.
#include <CLI/CLI.hpp>

void add_lidar_command(CLI::App& app);
