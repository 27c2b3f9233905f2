# spg-telemetry: subscribe to spgd's DDS telemetry (issue 6), print human or JSON lines, --stats.
add_executable(spg-telemetry src/main.cpp src/format.cpp src/json.cpp src/stream_stats.cpp
  src/subscriber.cpp)
target_link_libraries(spg-telemetry PRIVATE spg_dds_support CLI11::CLI11 Threads::Threads
  spg_warnings)
install(TARGETS spg-telemetry RUNTIME DESTINATION bin)
