# spg_vision: stereo calibration, tip/edge detection, triangulation, deflection. (The synthetic
# renderer is simulation: drivers/sim, library spg_sim.)
add_library(spg_vision STATIC
  calibration.cpp
  calibrate_stereo.cpp
  markers.cpp
  triangulation.cpp
  detection.cpp
  pipeline.cpp
  worker.cpp
  deflection.cpp
  image_header.cpp)
add_library(spg::vision ALIAS spg_vision)
# Its headers use cv::Mat and cv::Matx (opencv_core); the algorithms' modules are private; the two
# cameras are searched in parallel (Threads).
target_link_libraries(spg_vision PUBLIC spg_core opencv_core
  PRIVATE opencv_imgproc opencv_calib3d opencv_aruco Threads::Threads spg_warnings)
target_include_directories(spg_vision PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
set_target_properties(spg_vision PROPERTIES POSITION_INDEPENDENT_CODE ON)
