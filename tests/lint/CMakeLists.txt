# Lint (label lint): clang-format with the project's .clang-format over every tracked C++ file.
# Run alone with `ctest --preset default -L lint`. (clang_tidy.sh runs the project's .clang-tidy
# over the build's translation units by hand: `bash tests/lint/clang_tidy.sh clang-tidy . build/default 2`;
# it is not in the suite yet: the tree is not clean under it.)
find_program(SPG_CLANG_FORMAT NAMES clang-format-14 clang-format REQUIRED)

add_test(NAME lint.clang-format
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/clang_format.sh ${SPG_CLANG_FORMAT}
                 ${PROJECT_SOURCE_DIR})
set_tests_properties(lint.clang-format PROPERTIES LABELS lint TIMEOUT 300)
