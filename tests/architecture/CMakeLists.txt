# The layering of docs/architecture.md, checked on the source tree.
add_test(NAME architecture_layers
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/check_layers.sh ${PROJECT_SOURCE_DIR})
set_tests_properties(architecture_layers PROPERTIES LABELS unit)

# What spgd and the clients load at start (check_loaded_libraries.sh).
add_test(NAME architecture.loaded_libraries
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/check_loaded_libraries.sh $<TARGET_FILE:spgd>
                 $<TARGET_FILE:spgctl> $<TARGET_FILE:spg-telemetry>)
set_tests_properties(architecture.loaded_libraries PROPERTIES LABELS unit)
