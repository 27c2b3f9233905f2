# clients/: C++ client library, spgctl, the telemetry watcher and the Python example.
foreach(sub lib spgctl telemetry python)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${sub}/CMakeLists.txt)
    add_subdirectory(${sub})
  endif()
endforeach()
