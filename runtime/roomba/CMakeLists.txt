# floorcast::roomba: the iRobot Open Interface codec (pure bytes <-> typed values), wheel
# odometry from the encoder counts, and the driver (stream, safety, watchdog, reconnect).
# Links core and io (DESIGN.md "Seams"), and yaml-cpp privately for its configuration file.
add_library(floorcast_roomba STATIC
  src/config.cpp
  src/driver.cpp
  src/oi.cpp
  src/odometry.cpp
)
add_library(floorcast::roomba ALIAS floorcast_roomba)
target_include_directories(floorcast_roomba PUBLIC include)
target_link_libraries(floorcast_roomba PUBLIC floorcast::core floorcast::io PRIVATE yaml-cpp)
floorcast_warnings(floorcast_roomba)

floorcast_test(roomba_oi_test SOURCES src/oi_test.cpp src/config_test.cpp LIBS floorcast::roomba)

floorcast_fuzzer(oi_stream_fuzz SOURCES fuzz/oi_stream_fuzz.cpp LIBS floorcast::roomba
  CORPUS ${CMAKE_CURRENT_SOURCE_DIR}/fuzz/corpus)
floorcast_benchmark(roomba_bench SOURCES src/oi_stream_bench.cpp LIBS floorcast::roomba)
