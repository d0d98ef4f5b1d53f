# floors-tool: building.yaml and artifact queries for `make floors` (pipeline/floors.mk).
add_library(floors_lib STATIC src/floors.cpp)
target_include_directories(floors_lib PUBLIC src)
target_link_libraries(floors_lib PUBLIC floorcast::manifest floorcast::artifacts floorcast::core)
floorcast_warnings(floors_lib)

add_executable(floors-tool src/main.cpp)
target_link_libraries(floors-tool PRIVATE floors_lib CLI11::CLI11)
floorcast_warnings(floors-tool)

floorcast_test(floors_test SOURCES src/floors_test.cpp LIBS floors_lib)
