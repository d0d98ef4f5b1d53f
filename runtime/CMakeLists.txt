# The robot runtime. It links floorcast::core, floorcast::artifacts (HDF5 private to it), Eigen,
# CLI11 and yaml-cpp: nothing of OpenCV, CGAL or Embree (DESIGN.md "The runtime is lean").
add_subdirectory(mcl)
foreach(part logs replay app)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${part}/CMakeLists.txt)
    add_subdirectory(${part})
  endif()
endforeach()
