# Load on a real spgd: GetState from many client threads while sweeps run (load_getstate.cpp).
# The suite runs it briefly (16 threads, 3 s); the full run is documented in docs/daemon.md.
add_executable(spg-load-getstate load_getstate.cpp)
target_link_libraries(spg-load-getstate PRIVATE spg_integration_harness spg_warnings)
add_dependencies(spg-load-getstate spgd)
add_test(NAME load.getstate
         COMMAND spg-load-getstate --threads 16 --seconds 3 --min-calls 0)
set_tests_properties(load.getstate PROPERTIES LABELS "integration;bench" TIMEOUT 120
                     RUN_SERIAL ON)
