# floorcast::sim_roomba: the Roomba's Open Interface as a device model (bytes in, bytes and
# wheel motion out, hazards and faults in) and a pty server for it; roomba-sim is its thin CLI.
add_library(floorcast_sim_roomba STATIC
  src/oi_device.cpp
  src/pty_server.cpp
)
add_library(floorcast::sim_roomba ALIAS floorcast_sim_roomba)
target_include_directories(floorcast_sim_roomba PUBLIC include)
target_link_libraries(floorcast_sim_roomba PUBLIC floorcast::roomba floorcast::io)
floorcast_warnings(floorcast_sim_roomba)

add_executable(roomba-sim src/roomba_sim_main.cpp)
target_link_libraries(roomba-sim PRIVATE floorcast::sim_roomba CLI11::CLI11)
floorcast_warnings(roomba-sim)

floorcast_test(sim_roomba_test REAL_TIME SOURCES src/oi_device_test.cpp src/driver_sim_test.cpp
  LIBS floorcast::sim_roomba floorcast::roomba)
