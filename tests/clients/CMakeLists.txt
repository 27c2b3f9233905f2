# Unit tests of the clients: spgctl's parser and printers in-process, the plot script with gnuplot.
add_executable(spg_clients_unit_tests
  test_spgctl_args.cpp test_spgctl_output.cpp test_spgctl_progress.cpp test_plot.cpp
  test_spgctl_camera.cpp)
target_link_libraries(spg_clients_unit_tests PRIVATE spgctl_lib spg::test_support GTest::gtest_main
  spg_warnings)
gtest_discover_tests(spg_clients_unit_tests PROPERTIES LABELS unit DISCOVERY_TIMEOUT 30)
