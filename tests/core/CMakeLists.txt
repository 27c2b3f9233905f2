# Unit tests of the core science library (issue 2).
set(SPG_CORE_TESTS test_stats test_spa_model test_spa_fit test_default_model test_sensing
    test_planner test_classify test_profile_estimator)
foreach(t ${SPG_CORE_TESTS})
  add_executable(spg_core_${t} ${t}.cpp test_data.hpp)
  target_link_libraries(spg_core_${t}
    PRIVATE spg::core spg::test_support GTest::gtest GTest::gtest_main spg_warnings)
  gtest_discover_tests(spg_core_${t} PROPERTIES LABELS unit DISCOVERY_TIMEOUT 60)
endforeach()
