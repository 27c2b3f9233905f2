# spg-telemetry: subscribe to spgd's DDS telemetry (issue 6), print human or JSON lines, --stats.
add_executable(spg-telemetry src/main.cpp src/format.cpp src/json.cpp src/stream_stats.cpp
  src/subscriber.cpp)
target_link_libraries(spg-telemetry PRIVATE spg::dds_runtime CLI11::CLI11 Threads::Threads
  spg_warnings)
target_compile_definitions(spg-telemetry PRIVATE
  SPG_DEFAULT_DDS_CONFIG="${PROJECT_SOURCE_DIR}/deploy/cyclonedds-loopback.xml")
install(TARGETS spg-telemetry RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR} COMPONENT runtime)
