# spg_drivers: the driver interface, parameters, factory, sweep and calibration procedures, the
# mock simulation and the replay driver, in one static library.
set(SPG_DRIVERS_SOURCES
  driver.cpp params.cpp factory.cpp procedures.cpp sweep.cpp rig_calibration.cpp
  mock/mock_config.cpp mock/mock_physics.cpp mock/mock_driver.cpp mock/mock_devices.cpp mock/tubes.cpp
  replay/replay_driver.cpp replay/replay_recording.cpp)
set(_srcs "")
foreach(s ${SPG_DRIVERS_SOURCES})
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${s})
    list(APPEND _srcs ${s})
  endif()
endforeach()
add_library(spg_drivers STATIC ${_srcs})
target_include_directories(spg_drivers PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/../include
  PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(spg_drivers PUBLIC spg_core Threads::Threads ${OpenCV_LIBS}
  PRIVATE spg_warnings)
if(TARGET spg_vision)
  target_link_libraries(spg_drivers PUBLIC spg_vision)
endif()
if(TARGET opencv_imgcodecs)
  target_link_libraries(spg_drivers PRIVATE opencv_imgcodecs)  # replay of image folders
endif()
set_target_properties(spg_drivers PROPERTIES POSITION_INDEPENDENT_CODE ON)
