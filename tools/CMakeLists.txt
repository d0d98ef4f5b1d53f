# Tools around the pipeline: the campus generator (campus-gen), the helper of `make floors`
# (floors-tool), and the end-to-end tests of `make floors`, `make bundle` and `make deploy`
# (tests/pipeline/).
add_subdirectory(campus-gen)
add_subdirectory(floors)

# ---- end-to-end tests of pipeline/floors.mk and the bundle scripts (tests/pipeline/) ----------
# A stand-in for map-tools and raycast-gen, so the make logic is tested on its own.
add_executable(floors-fake-tool ${PROJECT_SOURCE_DIR}/tests/pipeline/fake_tool.cpp)
target_link_libraries(floors-fake-tool PRIVATE floorcast::manifest floorcast::artifacts floorcast::core)
floorcast_warnings(floors-fake-tool)

set(_pipeline_tests ${PROJECT_SOURCE_DIR}/tests/pipeline)
add_test(NAME pipeline.floors_make_logic
  COMMAND bash ${_pipeline_tests}/floors_test.sh ${PROJECT_SOURCE_DIR}
          $<TARGET_FILE:floors-tool> $<TARGET_FILE:floors-fake-tool>)
add_test(NAME pipeline.bundle_deploy_verify
  COMMAND bash ${_pipeline_tests}/bundle_test.sh ${PROJECT_SOURCE_DIR}
          $<TARGET_FILE:floors-tool> $<TARGET_FILE:floors-fake-tool>)
set_tests_properties(pipeline.floors_make_logic pipeline.bundle_deploy_verify PROPERTIES TIMEOUT 300)

# The real tools end to end on the two-room fixture.
add_test(NAME pipeline.floors_end_to_end
  COMMAND bash ${_pipeline_tests}/floors_e2e_test.sh ${PROJECT_SOURCE_DIR}
          $<TARGET_FILE:floors-tool> $<TARGET_FILE:map-tools> $<TARGET_FILE:raycast-gen>)
set_tests_properties(pipeline.floors_end_to_end PROPERTIES TIMEOUT 300)
