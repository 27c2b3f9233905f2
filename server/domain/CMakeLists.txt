# spg_domain: the gripper's domain service (Controller), its commands, results and records as
# plain C++ types. No protobuf, no gRPC: server/api adapts the wire to it.
add_library(spg_domain STATIC
  src/controller.cpp
  src/fit.cpp
  src/sense.cpp
  src/grasp.cpp
  src/recovery.cpp
  src/calibrate.cpp)
add_library(spg::domain ALIAS spg_domain)
target_include_directories(spg_domain PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include
  PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/src)
target_compile_definitions(spg_domain PRIVATE SPG_VERSION="${PROJECT_VERSION}")
target_link_libraries(spg_domain
  PUBLIC spg_core spg_vision spg_drivers spg_procedures spg_storage
  PRIVATE spg_warnings spdlog::spdlog opencv_imgproc)  # CalibrateCamera: grey (decode: spg_drivers)
set_target_properties(spg_domain PROPERTIES POSITION_INDEPENDENT_CODE ON)

# The domain's value types alone (records, settings), for the storage and the wire converters.
add_library(spg_domain_types INTERFACE)
add_library(spg::domain_types ALIAS spg_domain_types)
target_include_directories(spg_domain_types INTERFACE ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(spg_domain_types INTERFACE spg_core)
