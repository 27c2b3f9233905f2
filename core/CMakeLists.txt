# spg_core: the science. std, Eigen and OpenCV math only: no I/O, clocks or transport.
set(SPG_CORE_SOURCES error.cpp spa_model.cpp spa_fit.cpp default_model.cpp sensing.cpp
    sensing_uncertainty.cpp planner.cpp classify.cpp
    stats.cpp text_util.cpp)
set(_srcs "")
foreach(s ${SPG_CORE_SOURCES})
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/src/${s})
    list(APPEND _srcs src/${s})
  endif()
endforeach()
# The study's compression table, embedded from its one copy in the repository.
set(SPG_COMPRESSION_FILE ${PROJECT_SOURCE_DIR}/tests/data/compression_tests.csv)
set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS ${SPG_COMPRESSION_FILE})
file(READ ${SPG_COMPRESSION_FILE} SPG_COMPRESSION_CSV)
# The raw SPA calibration (Table 4): the mock's finger truth is a surface fitted to it.
set(SPG_CALIBRATION_FILE ${PROJECT_SOURCE_DIR}/tests/data/spa_calibration_srt_m3064.csv)
set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS ${SPG_CALIBRATION_FILE})
file(READ ${SPG_CALIBRATION_FILE} SPG_CALIBRATION_CSV)
configure_file(src/study_tables.cpp.in ${CMAKE_CURRENT_BINARY_DIR}/study_tables.cpp @ONLY)
add_library(spg_core ${_srcs} ${CMAKE_CURRENT_BINARY_DIR}/study_tables.cpp
  include/spg/core/error.hpp)
target_include_directories(spg_core PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(spg_core PUBLIC Eigen3::Eigen ${OpenCV_LIBS} PRIVATE spg_warnings)
set_target_properties(spg_core PROPERTIES POSITION_INDEPENDENT_CODE ON LINKER_LANGUAGE CXX)

# Vision (stereo calibration, detection, triangulation, deflection): library spg_vision.
if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/src/vision/CMakeLists.txt)
  add_subdirectory(src/vision)
endif()
