# Artifact formats. HDF5 is PRIVATE: consumers see value types and readers, never HDF5 headers.
add_library(floorcast_artifacts STATIC
  src/h5.cpp src/occupancy_grid.cpp src/ray_table.cpp src/navmesh.cpp src/info.cpp
  src/mapping_fault.cpp src/tile_cache.cpp)
add_library(floorcast::artifacts ALIAS floorcast_artifacts)
target_include_directories(floorcast_artifacts PUBLIC include)
target_link_libraries(floorcast_artifacts PUBLIC floorcast::core PRIVATE floorcast::hdf5 PkgConfig::ZSTD)
floorcast_warnings(floorcast_artifacts)

floorcast_test(artifacts_test
  SOURCES src/occupancy_grid_test.cpp src/ray_table_test.cpp src/ray_table_view_test.cpp
          src/navmesh_test.cpp src/hostile_artifacts_test.cpp src/compact_table_test.cpp
  LIBS floorcast::artifacts floorcast::hdf5 PkgConfig::ZSTD)

floorcast_benchmark(ray_table_benchmark SOURCES bench/ray_table_benchmark.cpp
  LIBS floorcast::artifacts)

# Fuzz targets of the three artifact readers (fuzz/); their seeds are written by the project's
# own writers: `artifact_fuzz_seeds pipeline/artifacts/fuzz/corpus` (outputs committed).
add_executable(artifact_fuzz_seeds fuzz/make_artifact_seeds.cpp)
target_link_libraries(artifact_fuzz_seeds PRIVATE floorcast::artifacts)
floorcast_warnings(artifact_fuzz_seeds)
foreach(kind grid rays navmesh)
  floorcast_fuzzer(${kind}_h5_fuzz SOURCES fuzz/${kind}_h5_fuzz.cpp
    LIBS floorcast::artifacts floorcast::hdf5
    CORPUS ${CMAKE_CURRENT_SOURCE_DIR}/fuzz/corpus/${kind})
endforeach()
floorcast_fuzzer(artifact_fields_fuzz SOURCES fuzz/artifact_fields_fuzz.cpp
  LIBS floorcast::artifacts floorcast::hdf5
  CORPUS ${CMAKE_CURRENT_SOURCE_DIR}/fuzz/corpus/fields)

# The compact layout's tile size: compression ratio and decompression time on a real table.
floorcast_benchmark(tile_size_benchmark SOURCES bench/tile_size_benchmark.cpp
  LIBS floorcast::artifacts PkgConfig::ZSTD)
