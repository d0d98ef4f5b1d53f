# The robot runtime. It links floorcast::core, floorcast::artifacts (HDF5 private to it), Eigen,
# CLI11 and yaml-cpp: nothing of OpenCV, CGAL or Embree (DESIGN.md "The runtime is lean").
add_subdirectory(io)
add_subdirectory(mcl)
add_subdirectory(nav)
add_subdirectory(logs)
add_subdirectory(replay)
add_subdirectory(bundle)
add_subdirectory(app)

# `map-tools from-log` (map-tools/src/from_log_command.cpp, compiled into map-tools when present)
# calls the renderer in floorcast::logs.
if(TARGET map-tools AND EXISTS ${PROJECT_SOURCE_DIR}/map-tools/src/from_log_command.cpp)
  target_link_libraries(map-tools PRIVATE floorcast::logs)
endif()
