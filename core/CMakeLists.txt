# spg_core: the science. std, Eigen and OpenCV math only: no I/O, clocks or transport.
# The study's compression table, embedded from its one copy in the repository.
set(SPG_COMPRESSION_FILE ${PROJECT_SOURCE_DIR}/tests/data/compression_tests.csv)
set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS ${SPG_COMPRESSION_FILE})
file(READ ${SPG_COMPRESSION_FILE} SPG_COMPRESSION_CSV)
# The raw SPA calibration (Table 4): the mock's finger truth is a surface fitted to it.
set(SPG_CALIBRATION_FILE ${PROJECT_SOURCE_DIR}/tests/data/spa_calibration_srt_m3064.csv)
set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS ${SPG_CALIBRATION_FILE})
file(READ ${SPG_CALIBRATION_FILE} SPG_CALIBRATION_CSV)
configure_file(src/study_tables.cpp.in ${CMAKE_CURRENT_BINARY_DIR}/study_tables.cpp @ONLY)
add_library(spg_core STATIC
  src/error.cpp src/spa_model.cpp src/spa_fit.cpp src/default_model.cpp src/sensing.cpp
  src/sensing_uncertainty.cpp src/model_lack_of_fit.cpp src/planner.cpp src/profile_estimator.cpp
  src/classify.cpp src/stats.cpp src/text_util.cpp
  ${CMAKE_CURRENT_BINARY_DIR}/study_tables.cpp)
add_library(spg::core ALIAS spg_core)
target_include_directories(spg_core PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
# Eigen is an implementation detail (no public header of spg_core includes it); no OpenCV here.
target_link_libraries(spg_core PRIVATE Eigen3::Eigen spg_warnings)
set_target_properties(spg_core PROPERTIES POSITION_INDEPENDENT_CODE ON LINKER_LANGUAGE CXX)

# Vision (stereo calibration, detection, triangulation, deflection): library spg_vision.
add_subdirectory(src/vision)
