# floorcast::sim_rplidar: an RPLIDAR A1 speaking the protocol's bytes on a pseudo-terminal,
# from a RangeSource (the world simulator of issue 12 reuses it); rplidar-sim is its CLI.
add_library(floorcast_sim_rplidar STATIC
  src/simulator.cpp
  src/pty_server.cpp
)
add_library(floorcast::sim_rplidar ALIAS floorcast_sim_rplidar)
target_include_directories(floorcast_sim_rplidar PUBLIC include)
target_link_libraries(floorcast_sim_rplidar PUBLIC floorcast::core floorcast::io floorcast::lidar)
floorcast_warnings(floorcast_sim_rplidar)

floorcast_test(sim_rplidar_test REAL_TIME SOURCES src/simulator_test.cpp LIBS floorcast::sim_rplidar)

add_executable(rplidar-sim app/rplidar_sim_main.cpp)
target_link_libraries(rplidar-sim PRIVATE floorcast::sim_rplidar CLI11::CLI11)
floorcast_warnings(rplidar-sim)
