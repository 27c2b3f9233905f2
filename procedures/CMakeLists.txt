# spg_procedures: the only code that moves the gripper, through the one Motion object of the
# actuation owner: settle rule, sensing sweep, rig calibration, grasp loop. Above the driver
# interface, below the daemon; no protobuf, gRPC, DDS or storage.
add_library(spg_procedures STATIC
  src/motion.cpp
  src/settle.cpp
  src/capture.cpp
  src/sweep.cpp
  src/ramp.cpp
  src/rig.cpp
  src/grasp_loop.cpp)
add_library(spg::procedures ALIAS spg_procedures)
target_include_directories(spg_procedures PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include
  PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/src)
target_link_libraries(spg_procedures PUBLIC spg_core spg_vision spg_drivers
  PRIVATE spg_warnings spdlog::spdlog)
set_target_properties(spg_procedures PROPERTIES POSITION_INDEPENDENT_CODE ON)
