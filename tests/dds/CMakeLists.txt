# DDS telemetry tests (issue 6): separate processes on loopback, each scenario with its own
# Cyclone DDS discovery tag (a copy of deploy/cyclonedds-loopback.xml), so they run in parallel.
add_executable(spg-telemetry-testpub testpub.cpp)
target_link_libraries(spg-telemetry-testpub PRIVATE spg_telemetry CLI11::CLI11 spg_warnings)

add_library(spg_ddstest_proc STATIC proc.cpp)
target_link_libraries(spg_ddstest_proc PRIVATE spg_warnings)

add_executable(spg-telemetry-systest systest_main.cpp scenarios_stream.cpp scenarios_late.cpp
  scenarios_daemon.cpp scenarios_two_daemons.cpp)
target_link_libraries(spg-telemetry-systest PRIVATE spg_ddstest_proc spg_warnings)

set(SPG_DDS_LOOPBACK_XML ${PROJECT_SOURCE_DIR}/deploy/cyclonedds-loopback.xml)
set(SPG_DDS_SCRATCH ${CMAKE_CURRENT_BINARY_DIR}/scratch)
file(MAKE_DIRECTORY ${SPG_DDS_SCRATCH})
foreach(scenario fanout late-joiner two-grippers bad-config)
  add_test(NAME dds.telemetry.${scenario}
           COMMAND spg-telemetry-systest ${scenario} $<TARGET_FILE:spg-telemetry-testpub>
                   $<TARGET_FILE:spg-telemetry> ${SPG_DDS_LOOPBACK_XML} ${SPG_DDS_SCRATCH})
  set_tests_properties(dds.telemetry.${scenario} PROPERTIES LABELS integration TIMEOUT 300)
endforeach()

# With the real daemon, when it is part of the build: its sweep on DDS, and a bad DDS config that
# leaves the gRPC API up, and two daemons told apart by key.
if(TARGET spgd AND TARGET spgctl)
  foreach(scenario daemon-sweep daemon-bad-dds daemon-two)
    add_test(NAME dds.telemetry.${scenario}
             COMMAND spg-telemetry-systest ${scenario} $<TARGET_FILE:spg-telemetry-testpub>
                     $<TARGET_FILE:spg-telemetry> ${SPG_DDS_LOOPBACK_XML} ${SPG_DDS_SCRATCH}
                     $<TARGET_FILE:spgd> $<TARGET_FILE:spgctl>)
    set_tests_properties(dds.telemetry.${scenario} PROPERTIES LABELS integration TIMEOUT 400)
  endforeach()
endif()

# In-process: the library reports failures as values and never throws.
add_executable(spg-telemetry-unit publisher_test.cpp)
target_link_libraries(spg-telemetry-unit PRIVATE spg_telemetry spg_ddstest_proc GTest::gtest_main
  spg_warnings)
target_compile_definitions(spg-telemetry-unit PRIVATE
  SPG_DDS_LOOPBACK_XML="${SPG_DDS_LOOPBACK_XML}" SPG_DDS_SCRATCH="${SPG_DDS_SCRATCH}")
add_test(NAME dds.telemetry.unit COMMAND spg-telemetry-unit)
set_tests_properties(dds.telemetry.unit PROPERTIES LABELS unit TIMEOUT 120)

if(SPG_BUILD_BENCHMARKS)
  add_executable(spg-telemetry-bench bench.cpp bench_daemon.cpp)
  target_link_libraries(spg-telemetry-bench PRIVATE spg_ddstest_proc spg_warnings)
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
