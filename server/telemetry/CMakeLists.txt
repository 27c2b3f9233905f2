# spg_telemetry: the DDS publishers of spgd (issue 6). DDS stays private: the public header has none.
add_library(spg_telemetry STATIC src/publisher.cpp src/convert.cpp src/convert_ros.cpp
  src/duplicate.cpp)
add_library(spg::telemetry ALIAS spg_telemetry)
target_include_directories(spg_telemetry PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(spg_telemetry PUBLIC spg_core PRIVATE spg::dds_runtime Threads::Threads spg_warnings)
set_target_properties(spg_telemetry PROPERTIES POSITION_INDEPENDENT_CODE ON)
