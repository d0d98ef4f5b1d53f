# Simulators that speak the devices' bytes on pseudo-terminals (DESIGN.md "sim/"), for tests
# now and for the world simulator next.
add_subdirectory(roomba)
add_subdirectory(rplidar)
add_subdirectory(world)
