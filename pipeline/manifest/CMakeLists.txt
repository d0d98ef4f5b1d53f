add_library(floorcast_manifest STATIC src/building.cpp)
add_library(floorcast::manifest ALIAS floorcast_manifest)
target_include_directories(floorcast_manifest PUBLIC include)
target_link_libraries(floorcast_manifest PUBLIC floorcast::core floorcast::artifacts PRIVATE yaml-cpp)
floorcast_warnings(floorcast_manifest)

floorcast_test(manifest_test SOURCES src/building_test.cpp LIBS floorcast::manifest)
