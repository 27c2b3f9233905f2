# DDS telemetry tests (issue 6): separate processes on loopback, each gtest with its own Cyclone DDS
# discovery tag (a copy of deploy/cyclonedds-loopback.xml), so they can run in parallel.
add_executable(spg-telemetry-testpub testpub.cpp)
target_link_libraries(spg-telemetry-testpub PRIVATE spg_telemetry CLI11::CLI11 spg_warnings)

set(SPG_DDS_LOOPBACK_XML ${PROJECT_SOURCE_DIR}/deploy/cyclonedds-loopback.xml)
set(SPG_DDS_SCRATCH ${CMAKE_CURRENT_BINARY_DIR}/scratch)
file(MAKE_DIRECTORY ${SPG_DDS_SCRATCH})

# Per-test configs and the JSON-line fields, shared by the tests and the benchmark.
add_library(spg_dds_test_common STATIC dds_common.cpp)
target_include_directories(spg_dds_test_common PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(spg_dds_test_common PUBLIC spg::test_support PRIVATE spg_warnings)

# The multi-process scenarios as gtests (test publisher, watcher, real spgd driven by spgctl;
# secure DDS, bound sockets, duplicate gripper ids).
add_executable(spg-telemetry-scenarios scenario.cpp test_stream.cpp test_late_and_config.cpp
  test_daemon.cpp daemon_scenario.cpp sockets.cpp test_security.cpp test_confinement.cpp
  test_duplicate.cpp test_slow_output.cpp)
target_link_libraries(spg-telemetry-scenarios PRIVATE spg_dds_test_common GTest::gtest_main
  spg_warnings)
target_compile_definitions(spg-telemetry-scenarios PRIVATE
  SPG_DDS_TESTPUB="$<TARGET_FILE:spg-telemetry-testpub>"
  SPG_DDS_CLIENT="$<TARGET_FILE:spg-telemetry>"
  SPG_DDS_LOOPBACK_XML="${SPG_DDS_LOOPBACK_XML}" SPG_DDS_SCRATCH="${SPG_DDS_SCRATCH}"
  SPG_DDS_SPGD="$<TARGET_FILE:spgd>" SPG_DDS_SPGCTL="$<TARGET_FILE:spgctl>"
  SPG_DDS_MAKE_SECURITY="${PROJECT_SOURCE_DIR}/deploy/make-dds-security.sh")
add_dependencies(spg-telemetry-scenarios spg-telemetry-testpub spg-telemetry spgd spgctl)
gtest_discover_tests(spg-telemetry-scenarios TEST_PREFIX dds.
  PROPERTIES LABELS integration TIMEOUT 400 DISCOVERY_TIMEOUT 30)

# In-process: the library reports failures as values and never throws.
add_executable(spg-telemetry-unit publisher_test.cpp)
target_link_libraries(spg-telemetry-unit PRIVATE spg_telemetry spg_dds_test_common
  GTest::gtest_main spg_warnings)
target_compile_definitions(spg-telemetry-unit PRIVATE
  SPG_DDS_LOOPBACK_XML="${SPG_DDS_LOOPBACK_XML}" SPG_DDS_SCRATCH="${SPG_DDS_SCRATCH}")
gtest_discover_tests(spg-telemetry-unit TEST_PREFIX dds.
  PROPERTIES LABELS unit TIMEOUT 120 DISCOVERY_TIMEOUT 30)

if(SPG_BUILD_BENCHMARKS)
  add_executable(spg-telemetry-bench bench.cpp bench_daemon.cpp)
  target_link_libraries(spg-telemetry-bench PRIVATE spg_dds_test_common spg_warnings)
  add_test(NAME dds.telemetry.bench
           COMMAND spg-telemetry-bench $<TARGET_FILE:spg-telemetry-testpub>
                   $<TARGET_FILE:spg-telemetry> ${SPG_DDS_LOOPBACK_XML} ${SPG_DDS_SCRATCH}
                   $<TARGET_FILE:spgd>)  # last: the daemon whose CPU at 1 kHz is measured
  set_tests_properties(dds.telemetry.bench PROPERTIES LABELS bench TIMEOUT 300 RUN_SERIAL ON)
endif()
