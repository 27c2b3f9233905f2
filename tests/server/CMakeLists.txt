# Unit tests of the daemon's parts, and the Gripper service in-process over a real channel.
add_executable(test_server_units test_config.cpp test_config_security.cpp test_storage.cpp
  test_status.cpp test_requests.cpp test_storage_calibration.cpp test_seed.cpp
  test_finger_side.cpp)
target_link_libraries(test_server_units PRIVATE spg_server spg_storage spg_api spg_wire GTest::gtest_main spg_warnings
  SQLite::SQLite3)
target_compile_definitions(test_server_units PRIVATE SPG_TEST_DATA="${SPG_TEST_DATA}")
gtest_discover_tests(test_server_units PROPERTIES LABELS unit DISCOVERY_TIMEOUT 60)

# The operation log's write-behind rows (a thread: also run under TSan); the storage alone.
add_executable(test_storage_oplog test_storage_oplog.cpp)
target_link_libraries(test_storage_oplog PRIVATE spg_storage spg::test_support GTest::gtest_main spg_warnings
  SQLite::SQLite3 Threads::Threads)
gtest_discover_tests(test_storage_oplog PROPERTIES LABELS unit DISCOVERY_TIMEOUT 60)

# The real Daemon (mock driver, temporary SQLite, 127.0.0.1:0) and a real client channel.
add_executable(test_server_service test_service_errors.cpp test_service_motion.cpp
  test_service_limits.cpp test_service_counts.cpp test_service_malformed.cpp
  test_service_standard_status.cpp test_service_progress.cpp test_service_camera.cpp)
target_link_libraries(test_server_service PRIVATE spg_server GTest::gtest_main spg_warnings
  spg::sim spg::test_support opencv_imgcodecs spg_grpc_health_proto)
target_compile_definitions(test_server_service PRIVATE SPG_TEST_DATA="${SPG_TEST_DATA}")
gtest_discover_tests(test_server_service PROPERTIES LABELS integration RUN_SERIAL TRUE
                     DISCOVERY_TIMEOUT 60)

# The spgd binary as a process (configuration errors, address file, SIGTERM).
add_test(NAME spgd_cli COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/spgd_cli_test.sh $<TARGET_FILE:spgd>
         $<TARGET_FILE:spgctl>)
set_tests_properties(spgd_cli PROPERTIES LABELS integration TIMEOUT 120)
