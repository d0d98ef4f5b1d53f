# The robot runtime. It links floorcast::core, floorcast::artifacts (HDF5 private to it), Eigen,
# CLI11 and yaml-cpp: nothing of OpenCV, CGAL or Embree (DESIGN.md "The runtime is lean").
add_subdirectory(io)
add_subdirectory(mcl)
foreach(part logs replay bundle app)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${part}/CMakeLists.txt)
    add_subdirectory(${part})
  endif()
endforeach()

# `map-tools from-log` (map-tools/src/from_log_command.cpp, compiled into map-tools when present)
# calls the renderer in floorcast::logs.
if(TARGET map-tools AND EXISTS ${PROJECT_SOURCE_DIR}/map-tools/src/from_log_command.cpp)
  target_link_libraries(map-tools PRIVATE floorcast::logs)
endif()
