# Benches of issue 15 (docs/performance.md): one program per row group of the figures table, each
# printing figures and ratios against a baseline run in the same invocation. The suite runs them
# briefly (--quick, label bench, no timed assertion) so that they cannot rot; the full run is the
# same command without --quick.
if(NOT SPG_BUILD_BENCHMARKS)
  return()
endif()

# The fit: core only.
add_library(spg_bench_common STATIC bench_common.cpp)
target_include_directories(spg_bench_common PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(spg_bench_common PUBLIC spg::test_support PRIVATE spg_warnings)

add_executable(spg-bench-fit bench_fit.cpp)
target_link_libraries(spg-bench-fit PRIVATE spg_bench_common spg_core spg_warnings)
add_test(NAME bench.fit COMMAND spg-bench-fit --quick --points 4000)
set_tests_properties(bench.fit PROPERTIES LABELS bench TIMEOUT 120)

if(NOT TARGET spg_integration_harness)
  return()
endif()

# The baseline server: a bare gRPC sync echo (echo.proto), its own process.
add_library(spg_bench_echo_proto STATIC echo.proto)
set(SPG_BENCH_GEN ${CMAKE_CURRENT_BINARY_DIR}/gen)
file(MAKE_DIRECTORY ${SPG_BENCH_GEN})
protobuf_generate(TARGET spg_bench_echo_proto LANGUAGE cpp PROTOC_OUT_DIR ${SPG_BENCH_GEN})
protobuf_generate(TARGET spg_bench_echo_proto LANGUAGE grpc
  PLUGIN protoc-gen-grpc=$<TARGET_FILE:gRPC::grpc_cpp_plugin>
  GENERATE_EXTENSIONS .grpc.pb.h .grpc.pb.cc PROTOC_OUT_DIR ${SPG_BENCH_GEN})
target_include_directories(spg_bench_echo_proto PUBLIC ${SPG_BENCH_GEN})
target_link_libraries(spg_bench_echo_proto PUBLIC protobuf::libprotobuf gRPC::grpc++)

add_executable(spg-bench-echo echo_server.cpp)
target_link_libraries(spg-bench-echo PRIVATE spg_bench_echo_proto spg_warnings)

foreach(name rpc lifecycle)
  add_executable(spg-bench-${name} bench_${name}.cpp)
  target_link_libraries(spg-bench-${name} PRIVATE spg_bench_common spg_bench_echo_proto spg_proto
    spg_integration_harness spg_warnings)
  target_compile_definitions(spg-bench-${name} PRIVATE
    SPG_BENCH_ECHO="$<TARGET_FILE:spg-bench-echo>")
  add_dependencies(spg-bench-${name} spg-bench-echo spgd)
endforeach()

foreach(row latency throughput grasp)
  add_test(NAME bench.rpc.${row} COMMAND spg-bench-rpc --quick --row ${row})
  set_tests_properties(bench.rpc.${row} PROPERTIES LABELS bench TIMEOUT 180 RUN_SERIAL ON)
endforeach()
add_test(NAME bench.lifecycle COMMAND spg-bench-lifecycle --quick)
set_tests_properties(bench.lifecycle PROPERTIES LABELS bench TIMEOUT 180 RUN_SERIAL ON)
