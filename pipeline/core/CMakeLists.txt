configure_file(include/floorcast/core/version.hpp.in
               ${CMAKE_CURRENT_BINARY_DIR}/generated/floorcast/core/version.hpp @ONLY)
add_library(floorcast_core STATIC
  src/atomic_file.cpp src/file_io.cpp src/geometry.cpp src/parse.cpp src/sha256.cpp src/units.cpp
  src/limits.cpp src/crc32c.cpp)
add_library(floorcast::core ALIAS floorcast_core)
target_include_directories(floorcast_core PUBLIC include ${CMAKE_CURRENT_BINARY_DIR}/generated)
floorcast_warnings(floorcast_core)

floorcast_test(core_test
  SOURCES src/geometry_test.cpp src/pose_test.cpp src/atomic_file_test.cpp src/sha256_test.cpp
          src/units_test.cpp src/parse_test.cpp src/limits_test.cpp src/crc32c_test.cpp
  LIBS floorcast::core)
