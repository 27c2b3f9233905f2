# Security of the gRPC API: roles, tokens, leases (unit), TLS/mTLS, the RPC x role matrix and the
# lease through the service (in-process daemon on 127.0.0.1:0, certificates made at test time by
# deploy/make-test-certs.sh), plaintext refused off loopback (the spgd binary), and what a packet
# capture of lo sees of DDS and gRPC traffic (wire_capture.py).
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

# On the wire (issue 12): a raw capture of lo (AF_PACKET, CAP_NET_RAW) while a real spgd serves.
# The marker (gripper_id) shows in plain RTPS / plaintext gRPC and never with DDS Security
# (governance ENCRYPT) / TLS. Without CAP_NET_RAW the script exits 77: reported as skipped.
set(spg_wire_args --spgd $<TARGET_FILE:spgd> --telemetry $<TARGET_FILE:spg-telemetry>
  --spgctl $<TARGET_FILE:spgctl> --make-dds-security ${PROJECT_SOURCE_DIR}/deploy/make-dds-security.sh
  --make-test-certs ${PROJECT_SOURCE_DIR}/deploy/make-test-certs.sh
  --dds-config ${PROJECT_SOURCE_DIR}/deploy/cyclonedds-loopback.xml
  --scratch ${CMAKE_CURRENT_BINARY_DIR}/wire)
foreach(mode dds grpc)
  add_test(NAME security.wire_${mode}_encrypted
           COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/wire_capture.py ${mode}
                   ${spg_wire_args})
  # RUN_SERIAL: the capture reads every frame of lo; while other tests flood it (1 kHz DDS, RPC
  # benches) a loaded machine can drop frames before the script reads them. One such failure
  # was seen once in a loaded ctest -j2 run and did not repeat (its output was not kept).
  set_tests_properties(security.wire_${mode}_encrypted PROPERTIES LABELS integration TIMEOUT 400
                       SKIP_RETURN_CODE 77 RUN_SERIAL TRUE)
endforeach()
