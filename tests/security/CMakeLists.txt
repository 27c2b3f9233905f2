# Security of the gRPC API: roles, tokens, leases (unit), TLS/mTLS, the RPC x role matrix and the
# lease through the service (in-process daemon on 127.0.0.1:0, certificates made at test time by
# deploy/make-test-certs.sh), plaintext refused off loopback (the spgd binary).
add_executable(test_security_units test_lease.cpp test_tokens.cpp test_security_config.cpp)
target_link_libraries(test_security_units PRIVATE spg_access spg_server GTest::gtest_main
                      spg_warnings)
gtest_discover_tests(test_security_units PROPERTIES LABELS unit DISCOVERY_TIMEOUT 60)

add_executable(test_security_service fixture.cpp test_access_matrix.cpp test_tls.cpp
  test_lease_service.cpp)
target_link_libraries(test_security_service PRIVATE spg_server spg_api GTest::gtest_main
                      gRPC::grpc++ spg_warnings)
target_compile_definitions(test_security_service PRIVATE SPG_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
# tests/server/raw_call.hpp: the one raw generic call of both suites.
target_include_directories(test_security_service PRIVATE ${PROJECT_SOURCE_DIR}/tests/server)
gtest_discover_tests(test_security_service PROPERTIES LABELS integration RUN_SERIAL TRUE
                     DISCOVERY_TIMEOUT 60)

add_test(NAME spgd_plaintext_refused
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/plaintext_refused_test.sh $<TARGET_FILE:spgd>)
set_tests_properties(spgd_plaintext_refused PROPERTIES LABELS integration TIMEOUT 90)
