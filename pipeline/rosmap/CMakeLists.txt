# The ROS map_server pair (image + YAML), read exactly as map_server reads it and written as
# map_saver writes it. OpenCV (decoding) and yaml-cpp are PRIVATE: consumers see OccupancyGrid.
add_library(floorcast_rosmap STATIC src/image_decode.cpp src/image_header.cpp src/ros_map.cpp)
add_library(floorcast::rosmap ALIAS floorcast_rosmap)
target_include_directories(floorcast_rosmap PUBLIC include)
target_link_libraries(floorcast_rosmap PUBLIC floorcast::core floorcast::artifacts
                      PRIVATE floorcast::opencv yaml-cpp)
floorcast_warnings(floorcast_rosmap)

floorcast_test(rosmap_test
  SOURCES src/image_header_test.cpp src/image_decode_test.cpp src/ros_map_test.cpp
  LIBS floorcast::rosmap floorcast::opencv)
target_compile_definitions(rosmap_test PRIVATE
  FLOORCAST_ROSMAP_TESTDATA="${CMAKE_CURRENT_SOURCE_DIR}/testdata")

floorcast_fuzzer(ros_yaml_fuzz SOURCES fuzz/ros_yaml_fuzz.cpp LIBS floorcast::rosmap
  CORPUS ${CMAKE_CURRENT_SOURCE_DIR}/fuzz/corpus)
