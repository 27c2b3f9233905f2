# spg_client: C++ client library of the spg.v1 Gripper service (deadline on every call).
if(NOT TARGET spg_proto)
  return()
endif()
add_library(spg_client STATIC src/client.cpp src/stream.cpp src/status_names.cpp)
target_include_directories(spg_client PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
# The messages are part of the interface; the stub and channel are not.
target_link_libraries(spg_client PUBLIC spg_proto PRIVATE spg_warnings)
