# Artifact formats. HDF5 is PRIVATE: consumers see value types and readers, never HDF5 headers.
add_library(floorcast_artifacts STATIC
  src/h5.cpp src/occupancy_grid.cpp src/ray_table.cpp src/navmesh.cpp src/info.cpp
  src/mapping_fault.cpp)
add_library(floorcast::artifacts ALIAS floorcast_artifacts)
target_include_directories(floorcast_artifacts PUBLIC include)
target_link_libraries(floorcast_artifacts PUBLIC floorcast::core PRIVATE floorcast::hdf5)
floorcast_warnings(floorcast_artifacts)

floorcast_test(artifacts_test
  SOURCES src/occupancy_grid_test.cpp src/ray_table_test.cpp src/ray_table_view_test.cpp
          src/navmesh_test.cpp src/hostile_artifacts_test.cpp
  LIBS floorcast::artifacts floorcast::hdf5)

floorcast_benchmark(ray_table_benchmark SOURCES bench/ray_table_benchmark.cpp
  LIBS floorcast::artifacts)
