# floorcast::roomba: the iRobot Open Interface codec (pure bytes <-> typed values), wheel
# odometry from the encoder counts, and the driver (stream, safety, watchdog, reconnect).
# Links core and io only (DESIGN.md "Seams").
add_library(floorcast_roomba STATIC
  src/driver.cpp
  src/oi.cpp
  src/odometry.cpp
)
add_library(floorcast::roomba ALIAS floorcast_roomba)
target_include_directories(floorcast_roomba PUBLIC include)
target_link_libraries(floorcast_roomba PUBLIC floorcast::core floorcast::io)
floorcast_warnings(floorcast_roomba)

floorcast_test(roomba_oi_test SOURCES src/oi_test.cpp LIBS floorcast::roomba)
