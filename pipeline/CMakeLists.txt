# The shared foundation: value types (core), the artifact formats (artifacts), the building
# manifest (manifest), and test helpers (testing). floorcast::core depends on nothing.
add_subdirectory(core)
add_subdirectory(testing)
add_subdirectory(artifacts)
add_subdirectory(manifest)
foreach(component rosmap)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${component}/CMakeLists.txt)
    add_subdirectory(${component})
  endif()
endforeach()
