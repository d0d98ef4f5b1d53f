# The robot runtime. It links floorcast::core, floorcast::artifacts (HDF5 private to it), Eigen,
# CLI11 and yaml-cpp: nothing of OpenCV, CGAL or Embree (DESIGN.md "The runtime is lean").
add_subdirectory(io)
add_subdirectory(roomba)
add_subdirectory(lidar)
add_subdirectory(mcl)
add_subdirectory(robot)
add_subdirectory(console)
add_subdirectory(nav)
add_subdirectory(replay)
add_subdirectory(bundle)
add_subdirectory(report)
add_subdirectory(app)

