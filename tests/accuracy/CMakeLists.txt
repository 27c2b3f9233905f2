# Accuracy and interval coverage on the mock against its truth (issue 11; docs/accuracy.md).
add_library(spg_accuracy_support STATIC mock_accuracy.cpp ramp_compare.cpp)
target_link_libraries(spg_accuracy_support PUBLIC spg_procedures spg_drivers PRIVATE spg_warnings)
add_executable(spg-accuracy-bench bench_accuracy.cpp)
target_link_libraries(spg-accuracy-bench PRIVATE spg_accuracy_support spg_warnings)
# Briefly in the suite (2 seeded sweeps a tube); the figures of docs/accuracy.md are from 20.
add_test(NAME accuracy.bench COMMAND spg-accuracy-bench 2)
set_tests_properties(accuracy.bench PROPERTIES LABELS bench TIMEOUT 1800)
add_executable(spg-accuracy-dump dump_steps.cpp)
target_link_libraries(spg-accuracy-dump PRIVATE spg_accuracy_support spg_warnings)
add_executable(spg-study-coverage study_coverage.cpp)
target_link_libraries(spg-study-coverage PRIVATE spg_core spg_test_support spg_warnings)
# Coverage of the 95 % intervals against the mock's truth (8 seeded sweeps a tube, about 40 s).
add_executable(spg_accuracy_test_coverage test_coverage.cpp)
target_link_libraries(spg_accuracy_test_coverage PRIVATE spg_accuracy_support GTest::gtest_main
  spg_warnings)
add_test(NAME accuracy.coverage COMMAND spg_accuracy_test_coverage)
# Label accuracy, not integration: hundreds of seeded sweeps through code paths the integration
# tests already run, so stage 3 of deploy/test.sh (ASan, -L "unit|integration") does not repeat
# them at ten times the cost; they run in stage 1 like every test.
set_tests_properties(accuracy.coverage PROPERTIES LABELS accuracy TIMEOUT 600)
# Step sweep against continuous ramp (docs/performance.md, "Continuous-ramp sensing").
add_executable(spg-ramp-bench bench_ramp.cpp)
target_link_libraries(spg-ramp-bench PRIVATE spg_accuracy_support spg_warnings)
add_test(NAME accuracy.ramp_bench COMMAND spg-ramp-bench 1)
set_tests_properties(accuracy.ramp_bench PROPERTIES LABELS bench TIMEOUT 600)
# Ramp against steps on the four tubes: accuracy against the truth, driver time, points.
add_executable(spg_accuracy_test_ramp test_ramp_vs_steps.cpp)
target_link_libraries(spg_accuracy_test_ramp PRIVATE spg_accuracy_support GTest::gtest_main
  spg_warnings)
add_test(NAME accuracy.ramp_vs_steps COMMAND spg_accuracy_test_ramp)
set_tests_properties(accuracy.ramp_vs_steps PROPERTIES LABELS accuracy TIMEOUT 600)
