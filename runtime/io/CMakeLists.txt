# floorcast::io: the robot's seams (Clock, ByteStream, ScanSource, BaseSource, DriveSink) and
# their real implementations (serial ports, pseudo-terminals, UDP). Links core only; the device
# drivers (roomba/, lidar/) link io and core and nothing else.
add_library(floorcast_io STATIC
  src/clock.cpp
  src/signals.cpp
  src/serial_port.cpp
  src/udp_socket.cpp
)
add_library(floorcast::io ALIAS floorcast_io)
target_include_directories(floorcast_io PUBLIC include)
target_link_libraries(floorcast_io PUBLIC floorcast::core)
floorcast_warnings(floorcast_io)

# Test-only fakes of every seam.
add_library(floorcast_io_testing INTERFACE)
add_library(floorcast::io_testing ALIAS floorcast_io_testing)
target_include_directories(floorcast_io_testing INTERFACE testing/include)
target_link_libraries(floorcast_io_testing INTERFACE floorcast::io)

floorcast_test(io_test SOURCES src/fakes_test.cpp LIBS floorcast::io floorcast::io_testing)
floorcast_test(io_serial_test SOURCES src/serial_port_test.cpp LIBS floorcast::io floorcast::io_testing)
floorcast_test(udp_socket_test SOURCES src/udp_socket_test.cpp LIBS floorcast::io)
