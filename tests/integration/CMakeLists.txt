# Integration tests: the real spgd binary as its own process on a free loopback port, the mock
# driver, per-test storage and config; driven through spgctl, the C++ client and the Python example.
# The suite's own part (spgd as a process, the mock's truth, the shared checks, a read-only look
# at the SQLite file) on top of spg::test_support (processes, temp dirs, files, the study's tables).
add_library(spg_integration_harness STATIC daemon.cpp truth.cpp checks.cpp db_probe.cpp)
target_include_directories(spg_integration_harness PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_compile_definitions(spg_integration_harness PUBLIC
  SPG_TEST_SPGD="$<TARGET_FILE:spgd>"
  SPG_TEST_SPGCTL="$<TARGET_FILE:spgctl>"
  SPG_TEST_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
  SPG_TEST_PYTHON="${Python3_EXECUTABLE}"
  SPG_TEST_PYTHON_STUBS="${SPG_PYTHON_STUBS_DIR}"
  SPG_TEST_GRPC_PY_STUBS="${CMAKE_CURRENT_BINARY_DIR}/grpc_py")
target_link_libraries(spg_integration_harness PUBLIC spg::test_support spg_client spg_drivers
  GTest::gtest PRIVATE spg_warnings SQLite::SQLite3)

set(SPG_INTEGRATION_TESTS job_client job_spgctl errors lifecycle python_example python_client
  progress_spgctl kill9 fingers)
foreach(name ${SPG_INTEGRATION_TESTS})
  add_executable(spg_it_${name} test_${name}.cpp)
  target_link_libraries(spg_it_${name} PRIVATE spg_integration_harness GTest::gtest_main
    spg_warnings)
  # The daemons and tools these tests spawn must be built first.
  add_dependencies(spg_it_${name} spgd spgctl)
  gtest_discover_tests(spg_it_${name} PROPERTIES LABELS integration TIMEOUT 300
    DISCOVERY_TIMEOUT 30)
endforeach()
add_dependencies(spg_it_python_example spg_python_stubs)
# The reflection client's messages (both versions) from Debian's grpc-proto, for
# tests/integration/python/check_reflection.py, which loads them by path.
set(grpc_py ${CMAKE_CURRENT_BINARY_DIR}/grpc_py)
set(refl_out)
foreach(v v1alpha v1)
  list(APPEND refl_out ${grpc_py}/grpc/reflection/${v}/reflection_pb2.py)
endforeach()
add_custom_command(OUTPUT ${refl_out}
  COMMAND ${CMAKE_COMMAND} -E make_directory ${grpc_py}
  COMMAND ${SPG_PROTOC} -I ${SPG_GRPC_PROTO_ROOT} --python_out=${grpc_py}
          grpc/reflection/v1alpha/reflection.proto grpc/reflection/v1/reflection.proto
  COMMENT "Generating the reflection messages for the Python reflection client" VERBATIM)
add_custom_target(spg_it_reflection_py DEPENDS ${refl_out})
add_dependencies(spg_it_python_client spg_python_stubs spg_it_reflection_py)
