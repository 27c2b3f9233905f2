# spg_drivers: the driver interface, parameters, factory, the mock simulation, the replay
# driver and the hardware driver (Modbus devices, the camera
# hook), in one static library. The procedures that move the gripper live in procedures/.
add_library(spg_drivers STATIC
  driver.cpp params.cpp factory.cpp
  mock/mock_config.cpp mock/mock_physics.cpp mock/mock_driver.cpp mock/mock_devices.cpp
  mock/tubes.cpp
  replay/replay_driver.cpp replay/replay_recording.cpp
  hardware/modbus_link.cpp hardware/modbus_values.cpp hardware/modbus_config.cpp
  hardware/modbus_regulator.cpp hardware/modbus_rig.cpp hardware/hardware_driver.cpp
  hardware/hardware_factory.cpp hardware/camera_factory.cpp)
add_library(spg::drivers ALIAS spg_drivers)
target_include_directories(spg_drivers PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/../include
  PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
# Frames carry cv::Mat (spg_vision's types, opencv_core); replay reads image folders (imgcodecs);
# the hardware driver's regulator and rig speak Modbus (libmodbus).
target_link_libraries(spg_drivers PUBLIC spg_core spg_vision Threads::Threads
  PRIVATE spg_warnings spg::sim opencv_imgcodecs PkgConfig::MODBUS)
set_target_properties(spg_drivers PROPERTIES POSITION_INDEPENDENT_CODE ON)
