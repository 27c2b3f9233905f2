# The domain service without a server: Controller + mock driver + in-memory storage.
add_executable(spg_domain_test test_controller.cpp test_grasp_range.cpp test_finger_models.cpp
  test_online_estimate.cpp)
target_link_libraries(spg_domain_test PRIVATE spg_domain spg::test_support GTest::gtest_main
  spg_warnings Threads::Threads)
gtest_discover_tests(spg_domain_test PROPERTIES LABELS unit DISCOVERY_TIMEOUT 60)

# CalibrateCamera (issue 10): rendered chessboard views (drivers/sim) through the Controller.
add_executable(spg_domain_camera_test test_calibrate_camera.cpp test_calibrate_capture.cpp)
target_link_libraries(spg_domain_camera_test PRIVATE spg_domain spg::sim spg::test_support
  opencv_imgcodecs opencv_videoio GTest::gtest_main spg_warnings)
gtest_discover_tests(spg_domain_camera_test PROPERTIES LABELS unit DISCOVERY_TIMEOUT 60)
