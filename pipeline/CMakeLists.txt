# The shared foundation: value types (core), the artifact formats (artifacts), the building
# manifest (manifest), robot logs and tracks (logs: below both the toolchain's `map-tools
# from-log` and the runtime), and test helpers (testing). floorcast::core depends on nothing.
add_subdirectory(core)
add_subdirectory(testing)
add_subdirectory(artifacts)
add_subdirectory(casters)
add_subdirectory(manifest)
add_subdirectory(logs)
add_subdirectory(rosmap)
add_subdirectory(picture)
