# spg_drivers: the driver interface, parameters, factory, the mock simulation, the replay
# driver and the camera device (camera/), in one static library. The procedures that move the
# gripper live in procedures/.
add_library(spg_drivers STATIC
  driver.cpp params.cpp factory.cpp
  mock/mock_config.cpp mock/mock_physics.cpp mock/mock_driver.cpp mock/mock_devices.cpp
  mock/tubes.cpp
  replay/replay_driver.cpp replay/replay_recording.cpp
  camera/camera_config.cpp camera/video_camera.cpp)
add_library(spg::drivers ALIAS spg_drivers)
target_include_directories(spg_drivers PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/../include
  PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(spg_drivers PUBLIC spg_core Threads::Threads ${OpenCV_LIBS}
  PRIVATE spg_warnings spg::sim)
if(TARGET spg_vision)
  target_link_libraries(spg_drivers PUBLIC spg_vision)
endif()
# The camera (camera/): cv::VideoCapture (V4L2, video files, image sequences).
find_package(OpenCV 4 REQUIRED COMPONENTS videoio imgcodecs)
target_link_libraries(spg_drivers PRIVATE opencv_videoio)
if(TARGET opencv_imgcodecs)
  target_link_libraries(spg_drivers PRIVATE opencv_imgcodecs)  # replay of image folders
endif()
set_target_properties(spg_drivers PROPERTIES POSITION_INDEPENDENT_CODE ON)
