add_library(floorcast_testing INTERFACE)
add_library(floorcast::testing ALIAS floorcast_testing)
target_include_directories(floorcast_testing INTERFACE include)
target_link_libraries(floorcast_testing INTERFACE GTest::gtest)

# Replaces the global operator new/delete of the test binary that links it, counting calls
# (floorcast/testing/allocations.hpp). An OBJECT library, so the replacement is always linked.
add_library(floorcast_counting_new OBJECT src/counting_new.cpp)
add_library(floorcast::counting_new ALIAS floorcast_counting_new)
target_include_directories(floorcast_counting_new PUBLIC include)
floorcast_warnings(floorcast_counting_new)
floorcast_test(counting_new_test SOURCES src/counting_new_test.cpp LIBS floorcast::counting_new)
