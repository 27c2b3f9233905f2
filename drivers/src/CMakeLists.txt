# spg_drivers: the driver interface, parameters, factory, the mock simulation, the replay
# driver, the hardware driver (Modbus devices) and the camera device (camera/), in one static
# library. The procedures that move the gripper live in procedures/.
add_library(spg_drivers STATIC
  driver.cpp params.cpp factory.cpp
  mock/mock_config.cpp mock/mock_physics.cpp mock/mock_driver.cpp mock/mock_devices.cpp
  mock/tubes.cpp mock/finger_surface.cpp mock/compression_test.cpp
  replay/replay_driver.cpp replay/replay_recording.cpp replay/image_file.cpp
  hardware/modbus_link.cpp hardware/modbus_values.cpp hardware/modbus_config.cpp
  hardware/modbus_regulator.cpp hardware/modbus_rig.cpp hardware/hardware_driver.cpp
  hardware/hardware_factory.cpp hardware/camera_factory.cpp
  camera/camera_config.cpp camera/video_camera.cpp camera/capture_source.cpp)
add_library(spg::drivers ALIAS spg_drivers)
target_include_directories(spg_drivers PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/../include
  PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
# Frames carry cv::Mat (spg_vision's types, opencv_core); the hardware driver's regulator and rig
# speak Modbus (libmodbus); the camera reads through cv::VideoCapture (videoio: V4L2, video files,
# image sequences).
target_link_libraries(spg_drivers PUBLIC spg_core spg_vision Threads::Threads
  PRIVATE spg_warnings spg::sim PkgConfig::MODBUS opencv_videoio ${CMAKE_DL_LIBS}
          Eigen3::Eigen)  # the mock's finger surface fit
# The replay of image folders loads libopencv_imgcodecs on its first read (replay/image_file.cpp).
# (videoio itself depends on imgcodecs, so a spgd with the camera code loads it at start anyway.)
target_compile_definitions(spg_drivers PRIVATE
  SPG_IMGCODECS_SONAME="$<TARGET_SONAME_FILE_NAME:opencv_imgcodecs>")
target_include_directories(spg_drivers PRIVATE
  $<TARGET_PROPERTY:opencv_imgcodecs,INTERFACE_INCLUDE_DIRECTORIES>)
set_target_properties(spg_drivers PROPERTIES POSITION_INDEPENDENT_CODE ON)
