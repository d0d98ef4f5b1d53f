# floorcast::nav: paths on the navigation mesh, routes across modules, path following and
# reactive avoidance. Pure computation over (pose, scan, bumps, time): no I/O, no CGAL/OpenCV.
add_library(floorcast_nav STATIC src/mesh_planner.cpp src/route.cpp src/follower.cpp src/sim.cpp
  src/detour.cpp)
add_library(floorcast::nav ALIAS floorcast_nav)
target_include_directories(floorcast_nav PUBLIC include)
target_link_libraries(floorcast_nav PUBLIC floorcast::core floorcast::artifacts floorcast::manifest
  floorcast::io)
floorcast_warnings(floorcast_nav)

# Test-only: hand-built meshes, free-space checks and the visibility-graph oracle.
add_library(floorcast_nav_testing INTERFACE)
add_library(floorcast::nav_testing ALIAS floorcast_nav_testing)
target_include_directories(floorcast_nav_testing INTERFACE testing/include)
target_link_libraries(floorcast_nav_testing INTERFACE floorcast::nav)

floorcast_test(nav_test SOURCES src/mesh_planner_test.cpp src/route_test.cpp src/follower_test.cpp
  LIBS floorcast::nav floorcast::nav_testing)
# The campus artifacts (`make floors`); tests and benchmarks skip when they are absent.
target_compile_definitions(nav_test PRIVATE FLOORCAST_FLOORS_DIR="${CMAKE_BINARY_DIR}/floors"
  FLOORCAST_BUILDING="${PROJECT_SOURCE_DIR}/data/building.yaml")

floorcast_test(nav_campus_sim_test SOURCES src/campus_sim_test.cpp
  LIBS floorcast::nav floorcast::nav_testing floorcast::picture)
target_compile_definitions(nav_campus_sim_test PRIVATE FLOORCAST_FLOORS_DIR="${CMAKE_BINARY_DIR}/floors")

floorcast_benchmark(nav_bench SOURCES src/nav_bench.cpp LIBS floorcast::nav floorcast::nav_testing)
if(TARGET nav_bench)
  target_compile_definitions(nav_bench PRIVATE FLOORCAST_FLOORS_DIR="${CMAKE_BINARY_DIR}/floors"
    FLOORCAST_BUILDING="${PROJECT_SOURCE_DIR}/data/building.yaml")
endif()
