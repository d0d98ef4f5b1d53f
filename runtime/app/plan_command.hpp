#pragma once
// `floorcast plan`: a route across the building's modules (floorcast::nav) to route.csv and
// an optional picture.
#include <CLI/CLI.hpp>

void add_plan_command(CLI::App& app);
