# The `floorcast` command: replay, eval, calibrate-sensor. A thin main over floorcast::replay.
add_executable(floorcast main.cpp)
target_link_libraries(floorcast PRIVATE floorcast::replay CLI11::CLI11)
floorcast_warnings(floorcast)
