# The Debian packages' files (issue 17; docs/deployment.md#make-package), by install() component:
# `runtime` is floorcast-runtime (the robot laptop), `tools` is floorcast-tools (the machine that
# prepares maps). scripts/package.sh installs each component into a staging tree with
# `cmake --install build --component C --prefix /usr --strip` and wraps it with dpkg-deb. The
# layout is Debian 12's: /etc, /lib/systemd/system and /lib/udev/rules.d are absolute, so these
# rules make packages, not a /usr/local installation.
include(GNUInstallDirs)

# No RUNPATH in the packaged binaries (lintian: custom-library-search-path). The only one CMake
# would add is the directory of Debian's HDF5 development link (hdf5/serial/libhdf5.so), while
# the library they load, libhdf5_serial.so.103, is in the standard directory. Not rewritten at
# install time either: CMake 3.25 fails to (it expects the build RUNPATH with a trailing ':').
set_target_properties(floorcast lidar-bridge map-tools raycast-gen PROPERTIES SKIP_BUILD_RPATH ON)
# Full RELRO (Debian's hardening "bindnow"): the symbol bindings are resolved at start and the
# GOT made read-only. Linker-only, so it touches neither the compiled code nor the tests.
foreach(_exe floorcast lidar-bridge map-tools raycast-gen)
  target_link_options(${_exe} PRIVATE -Wl,-z,relro -Wl,-z,now)
endforeach()

# floorcast-runtime
install(TARGETS floorcast lidar-bridge RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR} COMPONENT runtime)
file(GLOB _runtime_configs ${PROJECT_SOURCE_DIR}/runtime/config/*.yaml)
install(FILES ${_runtime_configs} DESTINATION ${CMAKE_INSTALL_DATADIR}/floorcast/config
  COMPONENT runtime)
# Conffiles (scripts/package.sh lists everything below /etc as one).
install(FILES etc/robot.yaml etc/lidar-bridge.conf DESTINATION /etc/floorcast COMPONENT runtime)
install(FILES systemd/floorcast.service systemd/lidar-bridge.service
  DESTINATION /lib/systemd/system COMPONENT runtime)
install(FILES udev/60-floorcast.rules DESTINATION /lib/udev/rules.d COMPONENT runtime)
install(FILES share/sysusers.conf DESTINATION lib/sysusers.d RENAME floorcast-runtime.conf
  COMPONENT runtime)
install(FILES share/tmpfiles.conf DESTINATION lib/tmpfiles.d RENAME floorcast-runtime.conf
  COMPONENT runtime)
install(FILES ${PROJECT_SOURCE_DIR}/docs/deployment.md ${PROJECT_SOURCE_DIR}/docs/running.md
  ${PROJECT_SOURCE_DIR}/docs/hardware.md ${PROJECT_SOURCE_DIR}/docs/console.md
  ${PROJECT_SOURCE_DIR}/docs/parameters.md ${PROJECT_SOURCE_DIR}/docs/mcl.md
  DESTINATION ${CMAKE_INSTALL_DATADIR}/doc/floorcast-runtime COMPONENT runtime)

# floorcast-tools
install(TARGETS map-tools raycast-gen RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR} COMPONENT tools)
# floorcast-tools-mpi: raycast-gen-mpi, the MPI build raycast-gen re-executes under mpirun
# (docs/scaling.md), in /usr/bin beside it. A package of its own so that floorcast-tools (and
# `make floors` on a workstation) does not pull in OpenMPI.
if(TARGET raycast-gen-mpi)
  set_target_properties(raycast-gen-mpi PROPERTIES SKIP_BUILD_RPATH ON)
  target_link_options(raycast-gen-mpi PRIVATE -Wl,-z,relro -Wl,-z,now)
  install(TARGETS raycast-gen-mpi RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR}
    COMPONENT tools-mpi)
  install(FILES ${PROJECT_SOURCE_DIR}/docs/scaling.md
    DESTINATION ${CMAKE_INSTALL_DATADIR}/doc/floorcast-tools-mpi COMPONENT tools-mpi)
endif()
install(FILES ${PROJECT_SOURCE_DIR}/docs/map-preparation.md ${PROJECT_SOURCE_DIR}/docs/raycast.md
  ${PROJECT_SOURCE_DIR}/docs/ros-maps.md ${PROJECT_SOURCE_DIR}/docs/campus.md
  DESTINATION ${CMAKE_INSTALL_DATADIR}/doc/floorcast-tools COMPONENT tools)
