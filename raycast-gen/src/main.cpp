// raycast-gen: builds, verifies and plots ray tables (docs/raycast.md). All logic is in
// floorcast::raycast; this only forwards.
#include <unistd.h>

#include <cstdlib>
#include <filesystem>
#include <iostream>

#include "floorcast/core/atomic_file.hpp"
#include "floorcast/raycast/cli.hpp"

namespace {
// Started by mpirun (OpenMPI sets OMPI_COMM_WORLD_SIZE) or another PMI launcher (PMI_SIZE,
// PMIX_SIZE) with more than one rank: the job is raycast-gen-mpi's, the MPI build beside this
// binary (docs/scaling.md), re-executed with the same arguments.
int mpi_world_size() {
  for (const char* v : {"OMPI_COMM_WORLD_SIZE", "PMI_SIZE", "PMIX_SIZE"})
    if (const char* s = std::getenv(v)) return std::atoi(s);
  return 1;
}
}  // namespace

int main(int argc, char** argv) {
  if (const int n = mpi_world_size(); n > 1) {
    std::error_code ec;
    const auto self = std::filesystem::read_symlink("/proc/self/exe", ec);
    const auto mpi = self.parent_path() / "raycast-gen-mpi";
    if (!ec && std::filesystem::exists(mpi)) {
      argv[0] = const_cast<char*>(mpi.c_str());
      ::execv(mpi.c_str(), argv);
    }
    std::cerr << "raycast-gen: started as one of " << n << " MPI ranks, but " << mpi.string()
              << " (the MPI build) is missing: every rank would cast the whole table; build the "
                 "raycast-gen-mpi target or run raycast-gen alone\n";
    return 1;
  }
  // SIGINT/SIGTERM/SIGHUP remove the half-written rays.h5.tmp.* before the process ends.
  floorcast::core::install_temporary_cleanup();
  return floorcast::raycast::run_cli(argc, argv, std::cout, std::cerr, isatty(STDERR_FILENO) == 1);
}
