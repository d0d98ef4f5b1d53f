add_library(floorcast_testing INTERFACE)
add_library(floorcast::testing ALIAS floorcast_testing)
target_include_directories(floorcast_testing INTERFACE include)
target_link_libraries(floorcast_testing INTERFACE GTest::gtest)
