# dds/: the hand-written DDS runtime (issue 9): RAII handles, domain opening from an XML file, topic
# names and QoS, shared by the publisher (server/telemetry) and the subscriber (clients/telemetry).
# The types it carries are generated in proto/dds (spg_dds_types). Our code: warnings on.
add_library(spg_dds_runtime STATIC src/domain.cpp src/security.cpp)
add_library(spg::dds_runtime ALIAS spg_dds_runtime)
target_include_directories(spg_dds_runtime PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(spg_dds_runtime PUBLIC spg_dds_types PRIVATE spg_warnings)
set_target_properties(spg_dds_runtime PROPERTIES POSITION_INDEPENDENT_CODE ON)
