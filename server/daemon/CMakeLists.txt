# spgd: the daemon. spg_server holds everything but main() (configuration, assembly of storage,
# driver, domain, gRPC and telemetry) so that tests run the daemon in-process.
add_library(spg_server STATIC
  src/config.cpp
  src/config_security.cpp
  src/security.cpp
  src/telemetry_sink.cpp
  src/reflection_v1.cpp
  src/health.cpp
  src/daemon.cpp
  src/supervisor.cpp)
add_library(spg::server ALIAS spg_server)
target_include_directories(spg_server PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include
  PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/src)
target_link_libraries(spg_server
  PUBLIC spg_domain spg_api spg_access spg_storage spg_drivers
  PRIVATE spg_warnings spg_telemetry gRPC::grpc++ gRPC::grpc++_reflection spg_grpc_health_proto
          spg_grpc_reflection_v1_proto
          yaml-cpp
          spdlog::spdlog Threads::Threads)

add_executable(spgd src/main.cpp)
target_link_libraries(spgd PRIVATE spg_server spg_warnings CLI11::CLI11 spdlog::spdlog)
install(TARGETS spgd RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR} COMPONENT runtime)
