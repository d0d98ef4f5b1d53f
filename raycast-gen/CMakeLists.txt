# raycast-gen: the ray table generator (docs/raycast.md), over the exact casters of
# floorcast::casters. Embree, TBB and OpenCV are PRIVATE: users of floorcast::raycast see value
# types, casters and cast_table, never their headers.
add_library(floorcast_raycast STATIC
  src/embree_scene.cpp src/cast_table.cpp src/verify.cpp src/plot.cpp src/cli.cpp)
add_library(floorcast::raycast ALIAS floorcast_raycast)
target_include_directories(floorcast_raycast PUBLIC include)
target_link_libraries(floorcast_raycast
  PUBLIC floorcast::casters floorcast::artifacts floorcast::core
  PRIVATE embree TBB::tbb floorcast::opencv CLI11::CLI11)
floorcast_warnings(floorcast_raycast)

add_executable(raycast-gen src/main.cpp)
target_link_libraries(raycast-gen PRIVATE floorcast::raycast)
floorcast_warnings(raycast-gen)

# The MPI build (docs/scaling.md): the same command line, the bands of tiles cast by the ranks of
# an MPI job. Its own binary, so raycast-gen needs no MPI runtime; raycast-gen re-executes it when
# started by mpirun. Built when an MPI C++ library is found (Debian: libopenmpi-dev).
find_package(MPI COMPONENTS CXX QUIET)
if(MPI_CXX_FOUND)
  add_executable(raycast-gen-mpi src/mpi_main.cpp)
  target_link_libraries(raycast-gen-mpi PRIVATE floorcast::raycast MPI::MPI_CXX)
  floorcast_warnings(raycast-gen-mpi)
  add_dependencies(raycast-gen raycast-gen-mpi)
endif()

floorcast_test(raycast_test
  SOURCES src/embree_scene_test.cpp src/cast_table_test.cpp src/verify_test.cpp src/cli_test.cpp
          src/real_map_test.cpp
  LIBS floorcast::raycast floorcast::casters_testing floorcast::hdf5)
target_compile_definitions(raycast_test PRIVATE RAYCAST_GEN_EXE="$<TARGET_FILE:raycast-gen>")
add_dependencies(raycast_test raycast-gen)
if(TARGET raycast-gen-mpi)
  target_compile_definitions(raycast_test PRIVATE RAYCAST_GEN_MPI=1)
endif()

# The benchmark's ray groupings (bench/packet_strategies.hpp) against the default's table.
floorcast_test(raycast_strategies_test SOURCES bench/packet_strategies_test.cpp
  LIBS floorcast::raycast floorcast::casters_testing)

floorcast_benchmark(raycast_benchmark
  SOURCES bench/raycast_benchmark.cpp
  LIBS floorcast::raycast floorcast::casters_testing)
