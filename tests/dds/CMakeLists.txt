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

# The multi-process scenarios as gtests; the daemon's only when spgd and spgctl are built.
set(spg_dds_scenarios test_stream.cpp test_late_and_config.cpp)
set(spg_dds_spgd "")
set(spg_dds_spgctl "")
if(TARGET spgd AND TARGET spgctl)
  list(APPEND spg_dds_scenarios test_daemon.cpp
    daemon_scenario.cpp sockets.cpp test_security.cpp test_confinement.cpp test_duplicate.cpp)
  set(spg_dds_spgd $<TARGET_FILE:spgd>)
  set(spg_dds_spgctl $<TARGET_FILE:spgctl>)
endif()
add_executable(spg-telemetry-scenarios scenario.cpp ${spg_dds_scenarios})
target_link_libraries(spg-telemetry-scenarios PRIVATE spg_dds_test_common GTest::gtest_main
  spg_warnings)
target_compile_definitions(spg-telemetry-scenarios PRIVATE
  SPG_DDS_TESTPUB="$<TARGET_FILE:spg-telemetry-testpub>"
  SPG_DDS_CLIENT="$<TARGET_FILE:spg-telemetry>"
  SPG_DDS_LOOPBACK_XML="${SPG_DDS_LOOPBACK_XML}" SPG_DDS_SCRATCH="${SPG_DDS_SCRATCH}"
  SPG_DDS_SPGD="${spg_dds_spgd}" SPG_DDS_SPGCTL="${spg_dds_spgctl}"
  SPG_DDS_MAKE_SECURITY="${PROJECT_SOURCE_DIR}/deploy/make-dds-security.sh")
add_dependencies(spg-telemetry-scenarios spg-telemetry-testpub spg-telemetry)
if(TARGET spgd AND TARGET spgctl)
  add_dependencies(spg-telemetry-scenarios spgd spgctl)
endif()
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
  set(spg_bench_spgd "")
  if(TARGET spgd)
    set(spg_bench_spgd $<TARGET_FILE:spgd>)  # the daemon's CPU at 1 kHz
  endif()
  add_test(NAME dds.telemetry.bench
           COMMAND spg-telemetry-bench $<TARGET_FILE:spg-telemetry-testpub>
                   $<TARGET_FILE:spg-telemetry> ${SPG_DDS_LOOPBACK_XML} ${SPG_DDS_SCRATCH}
                   ${spg_bench_spgd})
  set_tests_properties(dds.telemetry.bench PROPERTIES LABELS bench TIMEOUT 300 RUN_SERIAL ON)
endif()
