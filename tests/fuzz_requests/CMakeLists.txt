# fuzz_requests: one gRPC request into the Gripper service's handlers (fuzz_requests.cpp).
# SPG_FUZZ (clang, -fsanitize=fuzzer-no-link on the libraries): a libFuzzer executable, fuzzed
# from corpus/ (run.sh). Otherwise: the same entry point with replay_main.cpp, and a ctest that
# feeds it every file of corpus/ and regressions/ once.
add_executable(fuzz_requests fuzz_requests.cpp)
target_link_libraries(fuzz_requests PRIVATE spg_api spg_domain spg_storage spg_drivers
  spdlog::spdlog spg_warnings)
if(SPG_FUZZ)
  target_link_options(fuzz_requests PRIVATE -fsanitize=fuzzer)
else()
  target_sources(fuzz_requests PRIVATE replay_main.cpp)
  add_test(NAME fuzz_inputs.requests COMMAND fuzz_requests
    ${CMAKE_CURRENT_SOURCE_DIR}/corpus ${CMAKE_CURRENT_SOURCE_DIR}/regressions)
  set_tests_properties(fuzz_inputs.requests PROPERTIES LABELS unit TIMEOUT 300)
endif()
set_property(GLOBAL APPEND PROPERTY SPG_FUZZ_TARGETS fuzz_requests)

# The seed corpus generator (not built by default): `make_fuzz_requests_corpus <folder>`.
add_executable(make_fuzz_requests_corpus EXCLUDE_FROM_ALL make_corpus.cpp)
target_link_libraries(make_fuzz_requests_corpus PRIVATE spg_proto opencv_imgcodecs spg_warnings)
