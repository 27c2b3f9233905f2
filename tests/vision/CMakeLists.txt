# Vision: calibration I/O and calibration from boards, triangulation checks, deflection estimator,
# detection on frames of the synthetic renderer (spg::sim, drivers/sim) and the renderer itself.
# Benchmark: bench_vision (label bench).
add_executable(test_vision
  test_calibration_io.cpp
  test_triangulation.cpp
  test_deflection.cpp
  test_renderer.cpp
  test_pipeline_images.cpp
  test_calibrate.cpp
  test_image_header.cpp
  stats.hpp)
target_link_libraries(test_vision PRIVATE spg_vision spg::sim opencv_imgcodecs GTest::gtest_main spg_warnings)
gtest_discover_tests(test_vision PROPERTIES LABELS unit DISCOVERY_TIMEOUT 60)

if(SPG_BUILD_BENCHMARKS)
  find_package(benchmark QUIET)
  if(benchmark_FOUND)
    add_executable(bench_vision bench_vision.cpp)
    target_link_libraries(bench_vision PRIVATE spg_vision spg::sim benchmark::benchmark spg_warnings)
    add_test(NAME bench_vision COMMAND bench_vision --benchmark_min_time=0.05)
    set_tests_properties(bench_vision PROPERTIES LABELS bench)
  endif()
endif()
