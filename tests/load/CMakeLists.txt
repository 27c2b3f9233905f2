# Load on a real spgd: GetState from many client threads while sweeps run (load_getstate.cpp).
# The suite runs it briefly (16 threads, 3 s); the full run is documented in docs/daemon.md.
add_executable(spg-load-getstate load_getstate.cpp)
target_link_libraries(spg-load-getstate PRIVATE spg_integration_harness spg_warnings)
add_dependencies(spg-load-getstate spgd)
# Under AddressSanitizer (preset asan) freed memory waits in ASan's quarantine (256 MiB by
# default) instead of being reused, so resident memory grows with the calls whatever the code
# does (measured: +108 MiB over 4086 calls); the flat-memory bound is the default build's, and
# LeakSanitizer checks spgd's heap at its exit there instead.
set(_spg_load_rss_args)
if(SPG_SANITIZE MATCHES "address")
  set(_spg_load_rss_args --max-rss-growth-mib 1e9)
endif()
add_test(NAME load.getstate
         COMMAND spg-load-getstate --threads 16 --seconds 3 --min-calls 0 ${_spg_load_rss_args})
set_tests_properties(load.getstate PROPERTIES LABELS "integration;bench" TIMEOUT 120
                     RUN_SERIAL ON)
