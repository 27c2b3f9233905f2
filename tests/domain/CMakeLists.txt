# The domain service without a server: Controller + mock driver + in-memory storage.
add_executable(spg_domain_test test_controller.cpp test_grasp_range.cpp)
target_link_libraries(spg_domain_test PRIVATE spg_domain GTest::gtest_main spg_warnings
  Threads::Threads)
target_compile_definitions(spg_domain_test PRIVATE SPG_TEST_DATA="${SPG_TEST_DATA}")
gtest_discover_tests(spg_domain_test PROPERTIES LABELS unit DISCOVERY_TIMEOUT 60)
