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

floorcast_test(raycast_test
  SOURCES src/embree_scene_test.cpp src/cast_table_test.cpp src/verify_test.cpp src/cli_test.cpp
          src/real_map_test.cpp
  LIBS floorcast::raycast floorcast::casters_testing floorcast::hdf5)
target_compile_definitions(raycast_test PRIVATE RAYCAST_GEN_EXE="$<TARGET_FILE:raycast-gen>")
add_dependencies(raycast_test raycast-gen)

# The benchmark's ray groupings (bench/packet_strategies.hpp) against the default's table.
floorcast_test(raycast_strategies_test SOURCES bench/packet_strategies_test.cpp
  LIBS floorcast::raycast floorcast::casters_testing)

floorcast_benchmark(raycast_benchmark
  SOURCES bench/raycast_benchmark.cpp
  LIBS floorcast::raycast floorcast::casters_testing)
