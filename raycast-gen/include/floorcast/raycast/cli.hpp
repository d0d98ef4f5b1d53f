#pragma once
// The raycast-gen command line (docs/raycast.md#command-line), as a library function so tests
// run it in-process. main() only forwards argv and whether stderr is a terminal.
#include <filesystem>
#include <functional>
#include <ostream>

#include "floorcast/raycast/cast_table.hpp"

namespace floorcast::raycast {

// Returns the exit code: 0 on success, 1 on any error (printed as "raycast-gen: message" to
// err). Progress (percent, Mrays/s, ETA) goes to err only when err_is_terminal.
int run_cli(int argc, const char* const* argv, std::ostream& out, std::ostream& err,
            bool err_is_terminal);

// What casts and writes the table once the options are parsed: cast_table, or the MPI build's
// mpi_cast_table (raycast-gen-mpi, docs/scaling.md).
using CastTableFn = std::function<CastSummary(const artifacts::OccupancyGrid&, const CastOptions&,
                                              const std::filesystem::path&)>;
int run_cli(int argc, const char* const* argv, std::ostream& out, std::ostream& err,
            bool err_is_terminal, const CastTableFn& cast);

}  // namespace floorcast::raycast
