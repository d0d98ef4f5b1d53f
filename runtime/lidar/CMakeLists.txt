# floorcast::lidar: the RPLIDAR A1 protocol (pure functions), scan assembly, the driver over
# io::ByteStream, the UDP scan packet format, its receiver and lidar-bridge's loop. Links core
# and io only (DESIGN.md "Seams").
add_library(floorcast_lidar STATIC
  src/bridge.cpp
  src/crc32.cpp
  src/driver.cpp
  src/reconnecting.cpp
  src/protocol.cpp
  src/scan_assembler.cpp
  src/scan_csv.cpp
  src/udp_receiver.cpp
  src/udp_scan.cpp
)
add_library(floorcast::lidar ALIAS floorcast_lidar)
target_include_directories(floorcast_lidar PUBLIC include)
target_link_libraries(floorcast_lidar PUBLIC floorcast::core floorcast::io)
floorcast_warnings(floorcast_lidar)

floorcast_test(lidar_test
  SOURCES src/protocol_test.cpp src/scan_assembler_test.cpp src/driver_test.cpp
          src/crc32_test.cpp src/udp_scan_test.cpp src/udp_receiver_test.cpp src/scan_csv_test.cpp
  LIBS floorcast::lidar floorcast::io_testing)

# lidar-bridge: the RPLIDAR on a serial port -> UDP scan datagrams.
add_executable(lidar-bridge app/lidar_bridge_main.cpp)
target_link_libraries(lidar-bridge PRIVATE floorcast::lidar CLI11::CLI11)
floorcast_warnings(lidar-bridge)

floorcast_fuzzer(rplidar_node_fuzz SOURCES fuzz/node_parser_fuzz.cpp LIBS floorcast::lidar
  CORPUS ${CMAKE_CURRENT_SOURCE_DIR}/fuzz/corpus/nodes)
floorcast_fuzzer(udp_scan_fuzz SOURCES fuzz/udp_packet_fuzz.cpp LIBS floorcast::lidar floorcast::io_testing
  CORPUS ${CMAKE_CURRENT_SOURCE_DIR}/fuzz/corpus/udp)

floorcast_benchmark(lidar_benchmark SOURCES src/lidar_benchmark.cpp LIBS floorcast::lidar)

floorcast_test(lidar_allocation_test SOURCES src/allocation_test.cpp
  LIBS floorcast::counting_new floorcast::lidar floorcast::io_testing)
