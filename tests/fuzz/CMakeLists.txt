# Fuzz targets, one per parser of outside input (docs/fuzzing.md).
# SPG_FUZZ (preset `fuzz`, clang): libFuzzer executables; tests/fuzz/run.sh fuzzes them.
# Normal builds: the same entry points with replay_main.cpp, one ctest each that runs the seed
# corpus and every kept regression input once.
function(spg_fuzz_target name)
  add_executable(${name} ${name}.cpp ${ARGN})
  target_link_libraries(${name} PRIVATE spg_warnings)
  if(SPG_FUZZ)
    target_link_options(${name} PRIVATE -fsanitize=fuzzer)
  else()
    target_sources(${name} PRIVATE replay_main.cpp)
    string(REGEX REPLACE "^fuzz_" "" short ${name})
    add_test(NAME fuzz_inputs.${short} COMMAND ${name}
      ${CMAKE_CURRENT_SOURCE_DIR}/corpus/${short} ${CMAKE_CURRENT_SOURCE_DIR}/regressions/${short})
    set_tests_properties(fuzz_inputs.${short} PROPERTIES LABELS unit)
  endif()
  set_property(GLOBAL APPEND PROPERTY SPG_FUZZ_TARGETS ${name})
endfunction()

spg_fuzz_target(fuzz_calibration_csv)
target_link_libraries(fuzz_calibration_csv PRIVATE spg_core)

spg_fuzz_target(fuzz_spa_model)
target_link_libraries(fuzz_spa_model PRIVATE spg_core)

spg_fuzz_target(fuzz_compression_csv)
target_link_libraries(fuzz_compression_csv PRIVATE spg_core)

spg_fuzz_target(fuzz_stereo_calibration)
target_link_libraries(fuzz_stereo_calibration PRIVATE spg_vision)

spg_fuzz_target(fuzz_replay_csv)
target_link_libraries(fuzz_replay_csv PRIVATE spg_drivers)

spg_fuzz_target(fuzz_driver_params)
target_link_libraries(fuzz_driver_params PRIVATE spg_drivers)

# The daemon's config parser alone (spg_server would pull in gRPC, DDS and SQLite).
spg_fuzz_target(fuzz_daemon_config ${PROJECT_SOURCE_DIR}/server/daemon/src/config.cpp
  ${PROJECT_SOURCE_DIR}/server/daemon/src/config_security.cpp)
target_include_directories(fuzz_daemon_config PRIVATE ${PROJECT_SOURCE_DIR}/server/daemon/include
  ${PROJECT_SOURCE_DIR}/server/domain/include)
target_link_libraries(fuzz_daemon_config PRIVATE spg_drivers spg_access yaml-cpp)

# `cmake --build --preset fuzz --target spg_fuzz` builds them all.
get_property(_targets GLOBAL PROPERTY SPG_FUZZ_TARGETS)
add_custom_target(spg_fuzz DEPENDS ${_targets})
