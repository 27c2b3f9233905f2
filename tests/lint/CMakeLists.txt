# Lint (label lint): the project's own configs over the project's own code, failing on a finding.
#   lint.clang-format: .clang-format over every tracked C++ file;
#   lint.clang-tidy: .clang-tidy over the shipped translation units the build compiles and the
#     test-support library tests/support/src, not the test cases (clang_tidy.sh says why), and the
#     project's headers they include. It needs the generated headers, so it runs on a built tree,
#     as ctest does after the build. It is the longest test, so it is scheduled first and overlaps
#     the tests that wait on the mock's physics.
# Run alone with `ctest --preset default -L lint`.
find_program(SPG_CLANG_FORMAT NAMES clang-format-14 clang-format REQUIRED)
find_program(SPG_CLANG_TIDY NAMES clang-tidy-14 clang-tidy REQUIRED)

add_test(NAME lint.clang-format
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/clang_format.sh ${SPG_CLANG_FORMAT}
                 ${PROJECT_SOURCE_DIR})
set_tests_properties(lint.clang-format PROPERTIES LABELS lint TIMEOUT 300)

cmake_host_system_information(RESULT spg_cores QUERY NUMBER_OF_LOGICAL_CORES)
add_test(NAME lint.clang-tidy
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/clang_tidy.sh ${SPG_CLANG_TIDY}
                 ${PROJECT_SOURCE_DIR} ${PROJECT_BINARY_DIR} ${spg_cores})
set_tests_properties(lint.clang-tidy PROPERTIES LABELS lint TIMEOUT 2400 COST 10000)
