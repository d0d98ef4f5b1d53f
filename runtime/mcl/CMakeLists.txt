# floorcast::mcl: Monte Carlo Localization over a ray table view (floorcast::artifacts'
# RayTableView; HDF5 stays private to artifacts). Depends on core, artifacts and Eigen (the
# configuration file reader on yaml-cpp, privately).
add_library(floorcast_mcl STATIC
  src/config.cpp src/motion_model.cpp src/beam_model.cpp src/likelihood_field.cpp
  src/beam_sensor_model.cpp src/likelihood_field_model.cpp src/recovery.cpp
  src/cluster_estimate.cpp src/kld_sizer.cpp src/resampling.cpp src/particle_filter.cpp
  src/free_cell_sampler.cpp src/place_search.cpp)
add_library(floorcast::mcl ALIAS floorcast_mcl)
target_include_directories(floorcast_mcl PUBLIC include)
target_link_libraries(floorcast_mcl PUBLIC floorcast::core floorcast::artifacts Eigen3::Eigen PRIVATE yaml-cpp)
floorcast_warnings(floorcast_mcl)

# Test-only helpers: synthetic grids, in-memory tables and scans cast by floorcast::casters.
add_library(floorcast_mcl_testing INTERFACE)
add_library(floorcast::mcl_testing ALIAS floorcast_mcl_testing)
target_include_directories(floorcast_mcl_testing INTERFACE testing/include)
target_link_libraries(floorcast_mcl_testing INTERFACE floorcast::mcl floorcast::casters)

floorcast_test(mcl_test
  SOURCES src/config_test.cpp src/motion_model_test.cpp src/beam_model_test.cpp
          src/likelihood_field_test.cpp src/resampling_test.cpp src/particle_filter_test.cpp
          src/test_table_test.cpp src/sensor_model_test.cpp src/recovery_test.cpp
          src/cluster_estimate_test.cpp src/kld_sizer_test.cpp src/finite_estimate_test.cpp
          src/free_cell_sampler_test.cpp src/place_search_test.cpp
  LIBS floorcast::mcl floorcast::mcl_testing)


# Its own binary: it replaces the global operator new to count allocations.
floorcast_test(mcl_allocation_test SOURCES src/allocation_test.cpp
  LIBS floorcast::counting_new floorcast::mcl floorcast::mcl_testing)

floorcast_benchmark(mcl_bench SOURCES src/particle_filter_bench.cpp
  LIBS floorcast::mcl floorcast::mcl_testing)
