# floorcast::casters: the exact, pure-2D ray casters behind floorcast::RangeSource (reference,
# grid DDA, segments, the per-angle sweep) and the obstacle geometry they cast against. No
# Embree, TBB or OpenCV: raycast-gen builds its tables with them, the MCL tests cast their
# in-memory tables and scans with them. docs/raycast.md#casters.
add_library(floorcast_casters STATIC src/scene.cpp src/casters.cpp src/sweep.cpp)
add_library(floorcast::casters ALIAS floorcast_casters)
target_include_directories(floorcast_casters PUBLIC include)
target_link_libraries(floorcast_casters PUBLIC floorcast::artifacts floorcast::core)
floorcast_warnings(floorcast_casters)

# Test-only: maps built in code (rooms, a synthetic office floor plan) for the casters' and
# raycast-gen's tests and benchmark.
add_library(floorcast_casters_testing STATIC testing/src/test_maps.cpp)
add_library(floorcast::casters_testing ALIAS floorcast_casters_testing)
target_include_directories(floorcast_casters_testing PUBLIC testing/include)
target_link_libraries(floorcast_casters_testing PUBLIC floorcast::artifacts)
floorcast_warnings(floorcast_casters_testing)

floorcast_test(casters_test SOURCES src/scene_test.cpp src/casters_test.cpp
  LIBS floorcast::casters floorcast::casters_testing)
