# spg_api: the gRPC handlers of spg.v1.Gripper, one converter per message, and the one mapping of
# failures to gRPC statuses.
add_library(spg_api STATIC src/status.cpp src/rpc_status.cpp src/requests.cpp
  src/requests_camera.cpp src/progress.cpp src/access.cpp src/service.cpp)
add_library(spg::api ALIAS spg_api)
target_include_directories(spg_api PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(spg_api PUBLIC spg_domain spg_access spg_proto gRPC::grpc++
  PRIVATE spg_wire spg_warnings spdlog::spdlog)
set_target_properties(spg_api PROPERTIES POSITION_INDEPENDENT_CODE ON)
