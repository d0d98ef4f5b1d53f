# floorcast::sim_world: the world simulator of issue 12 (docs/simulator.md): the building's
# grids cast exactly (casters, no Embree), doors, lift cars, people, the robot's physics, the
# Roomba and RPLIDAR simulators on ptys, the real LIDAR bridge in-process; floorcast-sim is its
# thin main.
add_library(floorcast_sim_world STATIC
  src/building_map.cpp
  src/world.cpp
  src/outputs.cpp
  src/simulator.cpp
  src/cli.cpp
)
add_library(floorcast::sim_world ALIAS floorcast_sim_world)
target_include_directories(floorcast_sim_world PUBLIC include)
target_link_libraries(floorcast_sim_world
  PUBLIC floorcast::casters floorcast::manifest floorcast::nav floorcast::sim_roomba
         floorcast::sim_rplidar floorcast::lidar floorcast::io
  PRIVATE floorcast::picture floorcast::bundle CLI11::CLI11)
floorcast_warnings(floorcast_sim_world)

add_executable(floorcast-sim app/floorcast_sim_main.cpp)
target_link_libraries(floorcast-sim PRIVATE floorcast::sim_world)
floorcast_warnings(floorcast-sim)

floorcast_test(sim_world_test
  SOURCES src/building_map_test.cpp src/world_test.cpp src/simulator_test.cpp src/campus_test.cpp
  testing/fixture.cpp
  LIBS floorcast::sim_world floorcast::roomba floorcast::lidar)
target_include_directories(sim_world_test PRIVATE testing)
# The campus (`make floors`); its tests skip when the floors are absent.
target_compile_definitions(sim_world_test PRIVATE FLOORCAST_FLOORS_DIR="${CMAKE_BINARY_DIR}/floors"
  FLOORCAST_BUILDING="${PROJECT_SOURCE_DIR}/data/building.yaml")
