# The deterministic campus generator (docs/campus.md). A tool for people who extend the campus;
# the pipeline never runs it.
add_library(campus_gen STATIC src/shapes.cpp src/layouts.cpp src/exports.cpp)
target_include_directories(campus_gen PUBLIC src)
target_link_libraries(campus_gen PUBLIC floorcast::core floorcast::opencv)
floorcast_warnings(campus_gen)

add_executable(campus-gen src/main.cpp)
target_link_libraries(campus-gen PRIVATE campus_gen CLI11::CLI11)
floorcast_warnings(campus-gen)

floorcast_test(campus_gen_test SOURCES src/shapes_test.cpp src/exports_test.cpp LIBS campus_gen)
