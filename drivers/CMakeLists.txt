# drivers/: the hardware boundary (interface, factory), the mock simulation and the replay driver.
if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/src/CMakeLists.txt)
  add_subdirectory(src)
endif()
