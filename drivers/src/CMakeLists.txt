# spg_drivers: the driver interface, parameters, factory, the mock simulation, the replay
# driver, the hardware driver (Modbus devices) and the camera device (camera/), in one static
# library. The procedures that move the gripper live in procedures/.
add_library(spg_drivers STATIC
  driver.cpp params.cpp factory.cpp
  mock/mock_config.cpp mock/mock_physics.cpp mock/tube_curve.cpp mock/mock_driver.cpp
  mock/mock_devices.cpp mock/tubes.cpp mock/finger_surface.cpp mock/compression_test.cpp
  image_codecs.cpp replay/replay_driver.cpp replay/replay_recording.cpp
  hardware/modbus_link.cpp hardware/modbus_values.cpp hardware/modbus_config.cpp
  hardware/modbus_regulator.cpp hardware/modbus_rig.cpp hardware/hardware_driver.cpp
  hardware/hardware_factory.cpp hardware/camera_factory.cpp
  camera/camera_config.cpp camera/video_camera.cpp camera/capture_source.cpp
  camera/video_source_loader.cpp)
add_library(spg::drivers ALIAS spg_drivers)
target_include_directories(spg_drivers PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/../include
  PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
# Frames carry cv::Mat (spg_vision's types, opencv_core); the hardware driver's regulator and rig
# speak Modbus (libmodbus). OpenCV's videoio and imgcodecs are not linked: each pulls in over a
# hundred shared libraries (FFmpeg, GStreamer, GDAL, ...) that every start of spgd would load,
# whatever its driver. The camera reads through cv::VideoCapture in the module libspg_videoio
# (below, camera/video_source.hpp), the replay's image folders and CalibrateCamera decode through
# libopencv_imgcodecs (image_codecs.cpp); both are loaded (dlopen) on first use.
target_link_libraries(spg_drivers PUBLIC spg_core spg_vision Threads::Threads
  PRIVATE spg_warnings spg::sim PkgConfig::MODBUS ${CMAKE_DL_LIBS}
          Eigen3::Eigen)  # the mock's finger surface fit
target_compile_definitions(spg_drivers PRIVATE
  SPG_IMGCODECS_SONAME="$<TARGET_SONAME_FILE_NAME:opencv_imgcodecs>"
  SPG_VIDEOIO_MODULE_NAME="$<TARGET_FILE_NAME:spg_videoio>"
  SPG_VIDEOIO_INSTALL_SUBDIR="${CMAKE_INSTALL_LIBDIR}/spg/modules"
  SPG_VIDEOIO_BUILD_PATH="$<TARGET_FILE:spg_videoio>")
target_include_directories(spg_drivers PRIVATE  # the declarations and constants only
  $<TARGET_PROPERTY:opencv_imgcodecs,INTERFACE_INCLUDE_DIRECTORIES>
  $<TARGET_PROPERTY:opencv_videoio,INTERFACE_INCLUDE_DIRECTORIES>)

# libspg_videoio: the camera's cv::VideoCapture (camera/video_module.cpp). Built with spg_drivers,
# so that every program of the build tree finds it there; installed beside spgd's libdir.
add_library(spg_videoio MODULE camera/video_module.cpp)
target_include_directories(spg_videoio PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(spg_videoio PRIVATE opencv_videoio opencv_core spg_warnings)
set_target_properties(spg_videoio PROPERTIES CXX_VISIBILITY_PRESET hidden
  VISIBILITY_INLINES_HIDDEN ON)
add_dependencies(spg_drivers spg_videoio)
# Not straight in <libdir>/spg: CPack would add an ldconfig postinst for a private module.
install(TARGETS spg_videoio LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR}/spg/modules
        COMPONENT runtime)
set_target_properties(spg_drivers PROPERTIES POSITION_INDEPENDENT_CODE ON)
