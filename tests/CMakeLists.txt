find_package(GTest REQUIRED)
include(GoogleTest)
set(SPG_TEST_DATA ${CMAKE_CURRENT_SOURCE_DIR}/data)

# The shared test-support library (tests/support), then one folder per area; each registers its
# tests with a CTest label (unit, integration, bench).
add_subdirectory(support)
foreach(area architecture core vision drivers procedures domain server security clients integration
             dds interop load fuzz fuzz_requests)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${area}/CMakeLists.txt)
    add_subdirectory(${area})
  endif()
endforeach()
