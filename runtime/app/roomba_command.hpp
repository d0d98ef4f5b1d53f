#pragma once
// `floorcast roomba --port P status|drive|beep`: commissioning the Roomba (docs/hardware.md).
#include <CLI/CLI.hpp>

// Adds the subcommand; it runs from CLI11's callback during parse and reports failure as
// "floorcast: message" on stderr with exit code 1 (a CLI::RuntimeError the main's exit handles).
void add_roomba_command(CLI::App& app);
