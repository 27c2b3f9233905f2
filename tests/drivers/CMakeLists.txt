# Tests of the drivers (issue 4): interface, factory, limits, mock physics, faults, replay,
# and the procedures against the mock's ground truth and the study's data.
function(spg_driver_test name label)
  add_executable(${name} ${ARGN})
  target_link_libraries(${name} PRIVATE spg_drivers spg_procedures spg::test_support GTest::gtest
    GTest::gtest_main spg_warnings)
  gtest_discover_tests(${name} PROPERTIES LABELS ${label} DISCOVERY_TIMEOUT 60)
endfunction()

spg_driver_test(spg_drivers_unit unit
  test_params_factory.cpp test_lifecycle_limits.cpp test_mock_physics.cpp test_mock_free_object.cpp
  test_mock_truth.cpp
  test_replay.cpp)
spg_driver_test(spg_drivers_faults unit test_faults.cpp)
spg_driver_test(spg_drivers_integration integration
  test_sense_tubes.cpp test_rig_fit.cpp test_replay_vs_live.cpp test_rendered.cpp)
target_link_libraries(spg_drivers_integration PRIVATE opencv_imgcodecs)  # writes PNG recordings

# The camera (issue 10): parameters and failures (unit), rendered frames through real video files
# and image sequences (integration).
spg_driver_test(spg_drivers_camera_unit unit test_camera_params.cpp)
spg_driver_test(spg_drivers_camera_module unit test_camera_module.cpp)
spg_driver_test(spg_drivers_camera_module_install unit test_camera_module_install.cpp)
target_compile_definitions(spg_drivers_camera_module_install PRIVATE
  SPG_VIDEOIO_INSTALL_SUBDIR="${CMAKE_INSTALL_LIBDIR}/spg/modules"
  SPG_VIDEOIO_BUILD_PATH="$<TARGET_FILE:spg_videoio>")
spg_driver_test(spg_drivers_camera_video integration test_camera_video.cpp)
foreach(t spg_drivers_camera_unit spg_drivers_camera_module spg_drivers_camera_module_install
          spg_drivers_camera_video)
  target_link_libraries(${t} PRIVATE spg::sim spg_vision opencv_videoio opencv_imgcodecs)
endforeach()
