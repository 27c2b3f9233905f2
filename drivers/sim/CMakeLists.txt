# spg_sim: the synthetic stereo renderer (simulation, not science) used by the mock camera and
# the vision tests. Builds on spg_vision's types and calibration; core/ keeps no rendering.
add_library(spg_sim STATIC src/renderer.cpp src/raster.cpp src/projection.cpp)
add_library(spg::sim ALIAS spg_sim)
target_include_directories(spg_sim PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include
  PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/src)
# Renders with OpenCV's imgproc (drawing, blur), calib3d (projection, undistortion) and aruco.
target_link_libraries(spg_sim PUBLIC spg_vision spg_core
  PRIVATE opencv_imgproc opencv_calib3d opencv_aruco spg_warnings)
set_target_properties(spg_sim PROPERTIES POSITION_INDEPENDENT_CODE ON)
