# The Debian packages (tests/package/package_test.sh): built once by package.build into
# build/tests/package, then checked by lintian, read with dpkg-deb, installed into a throw-away
# root and deployed into one (docs/deployment.md#make-package).
set(_pkg_work ${CMAKE_CURRENT_BINARY_DIR})
set(_pkg_test bash ${CMAKE_CURRENT_SOURCE_DIR}/package_test.sh)
add_test(NAME package.build
  COMMAND ${_pkg_test} build ${PROJECT_SOURCE_DIR} ${CMAKE_BINARY_DIR} ${_pkg_work})
set_tests_properties(package.build PROPERTIES FIXTURES_SETUP packages TIMEOUT 300)
foreach(step lintian contents install deploy deploy_host)
  add_test(NAME package.${step}
    COMMAND ${_pkg_test} ${step} ${PROJECT_SOURCE_DIR} ${CMAKE_BINARY_DIR} ${_pkg_work})
  set_tests_properties(package.${step} PROPERTIES FIXTURES_REQUIRED packages TIMEOUT 300
    SKIP_RETURN_CODE 77)
endforeach()
