add_library(floorcast_manifest STATIC src/building.cpp)
add_library(floorcast::manifest ALIAS floorcast_manifest)
target_include_directories(floorcast_manifest PUBLIC include)
target_link_libraries(floorcast_manifest PUBLIC floorcast::core floorcast::artifacts PRIVATE yaml-cpp)
floorcast_warnings(floorcast_manifest)

floorcast_test(manifest_test SOURCES src/building_test.cpp LIBS floorcast::manifest)

floorcast_fuzzer(building_yaml_fuzz SOURCES fuzz/building_yaml_fuzz.cpp LIBS floorcast::manifest
  CORPUS ${CMAKE_CURRENT_SOURCE_DIR}/fuzz/corpus)
