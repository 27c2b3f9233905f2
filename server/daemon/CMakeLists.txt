# spgd: the daemon. spg_server holds everything but main() so that tests run the service in-process.
set(SPG_TEMPLATES_FILE ${CMAKE_CURRENT_SOURCE_DIR}/../../deploy/templates/compression_tests.csv)
set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS ${SPG_TEMPLATES_FILE})
file(READ ${SPG_TEMPLATES_FILE} SPG_TEMPLATES_CSV)
configure_file(src/builtin_templates.cpp.in ${CMAKE_CURRENT_BINARY_DIR}/builtin_templates.cpp @ONLY)

add_library(spg_server STATIC
  src/config.cpp
  src/status.cpp
  src/storage.cpp
  src/convert.cpp
  src/actuation.cpp
  src/controller.cpp
  src/fit.cpp
  src/sense.cpp
  src/grasp.cpp
  src/service.cpp
  src/telemetry_sink.cpp
  src/daemon.cpp
  ${CMAKE_CURRENT_BINARY_DIR}/builtin_templates.cpp)
target_include_directories(spg_server PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include
  PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/src)
target_compile_definitions(spg_server PRIVATE SPG_VERSION="${PROJECT_VERSION}")
target_link_libraries(spg_server
  PUBLIC spg_core spg_drivers spg_proto gRPC::grpc++
  PRIVATE spg_warnings spg_telemetry gRPC::grpc++_reflection yaml-cpp SQLite::SQLite3
          spdlog::spdlog Threads::Threads)
if(TARGET spg_vision)
  target_link_libraries(spg_server PUBLIC spg_vision)
endif()

add_executable(spgd src/main.cpp)
target_link_libraries(spgd PRIVATE spg_server spg_warnings CLI11::CLI11 spdlog::spdlog)
install(TARGETS spgd RUNTIME DESTINATION bin)
