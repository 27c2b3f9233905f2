# spg_wire: conversions between the core's and the domain's value types and spg.v1 messages.
add_library(spg_wire STATIC src/convert.cpp src/convert_camera.cpp)
add_library(spg::wire ALIAS spg_wire)
target_include_directories(spg_wire PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(spg_wire PUBLIC spg_domain_types spg_proto PRIVATE spg_warnings)
set_target_properties(spg_wire PROPERTIES POSITION_INDEPENDENT_CODE ON)
