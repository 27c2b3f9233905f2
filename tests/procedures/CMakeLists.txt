# The procedures and the one actuation path, on the mock, without gRPC or a daemon.
add_executable(spg_procedures_test test_motion.cpp test_ramp.cpp)
target_link_libraries(spg_procedures_test PRIVATE spg_procedures GTest::gtest_main spg_warnings
  Threads::Threads)
gtest_discover_tests(spg_procedures_test PROPERTIES LABELS unit DISCOVERY_TIMEOUT 60)
