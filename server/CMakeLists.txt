# server/: the daemon. telemetry/ is the DDS publisher library; the rest is spgd.
foreach(sub telemetry daemon)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${sub}/CMakeLists.txt)
    add_subdirectory(${sub})
  endif()
endforeach()
