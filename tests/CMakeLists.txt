find_package(GTest REQUIRED)
include(GoogleTest)
set(SPG_TEST_DATA ${CMAKE_CURRENT_SOURCE_DIR}/data)

# The shared test-support library (tests/support), then one folder per area; each registers its
# tests with a CTest label (unit, integration, bench).
add_subdirectory(support)
# A missing folder is a configure error, never a silently smaller suite.
foreach(area architecture core vision drivers procedures domain server security clients integration
             accuracy dds interop load bench fuzz fuzz_requests hardware lint)
  add_subdirectory(${area})
endforeach()

# The installed CMake package: install this build into a scratch prefix, build the consumer project
# tests/consumer against it with find_package(spg CONFIG) and run it.
add_test(NAME package.consumer
         COMMAND ${CMAKE_COMMAND} -DSPG_BUILD_DIR=${CMAKE_BINARY_DIR}
                 -DSPG_CONSUMER_SOURCE=${CMAKE_CURRENT_SOURCE_DIR}/consumer
                 -DSPG_SCRATCH=${CMAKE_CURRENT_BINARY_DIR}/consumer
                 -DSPG_GENERATOR=${CMAKE_GENERATOR} -DSPG_BUILD_TYPE=${CMAKE_BUILD_TYPE}
                 -DSPG_SANITIZE=${SPG_SANITIZE}
                 -P ${CMAKE_CURRENT_SOURCE_DIR}/consumer/check_package.cmake)
set_tests_properties(package.consumer PROPERTIES LABELS integration TIMEOUT 600)

# The Debian packages (cmake/packaging.cmake): built by CPack, inspected, unpacked and run.
add_test(NAME package.deb
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/package/check_deb.sh ${CMAKE_BINARY_DIR}
                 ${CMAKE_CURRENT_BINARY_DIR}/package_deb)
set_tests_properties(package.deb PROPERTIES LABELS integration TIMEOUT 600)

# deploy/spgd.service checked offline by systemd-analyze (verify with ExecStart at the built spgd,
# and systemd's reading of the network confinement); skipped without systemd-analyze.
add_test(NAME deploy.systemd_unit
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/package/check_systemd_unit.sh
                 ${PROJECT_SOURCE_DIR}/deploy/spgd.service $<TARGET_FILE:spgd>)
set_tests_properties(deploy.systemd_unit PROPERTIES LABELS integration TIMEOUT 120
                     SKIP_RETURN_CODE 77)
