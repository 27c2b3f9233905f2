# DDS types of the telemetry (issue 6) and their ROS 2-shaped twins (ros2.idl, issue 13), generated
# once by Cyclone's idlc and wrapped once in a static library (the runtime that uses them is dds/,
# spg_dds_runtime). spg_dds_idl is an INTERFACE target carrying the generated C files: it is linked
# PRIVATE so they are compiled here only, without spg_warnings; consumers get the header directory.
idlc_generate(TARGET spg_dds_idl FILES ${CMAKE_CURRENT_SOURCE_DIR}/telemetry.idl
  ${CMAKE_CURRENT_SOURCE_DIR}/ros2.idl)
add_library(spg_dds_types STATIC)
add_library(spg::dds_types ALIAS spg_dds_types)
target_link_libraries(spg_dds_types PRIVATE spg_dds_idl PUBLIC CycloneDDS::ddsc)
target_include_directories(spg_dds_types PUBLIC ${CMAKE_CURRENT_BINARY_DIR})
set_target_properties(spg_dds_types PROPERTIES POSITION_INDEPENDENT_CODE ON LINKER_LANGUAGE C)
