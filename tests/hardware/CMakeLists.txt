# Tests of the hardware driver (issue 10): the Modbus register map and devices against libmodbus's
# own server in process (unit), and spgd with driver.kind hardware against a Modbus regulator
# simulator written with pymodbus, a separate process (integration). Every test of this folder also
# carries the label `hardware` (ctest -L hardware).
set_property(DIRECTORY APPEND PROPERTY LABELS hardware)
add_library(spg_hardware_test_support STATIC modbus_test_server.cpp camera_peer/mjpeg_server.cpp)
target_include_directories(spg_hardware_test_support PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}
  ${CMAKE_CURRENT_SOURCE_DIR}/camera_peer)
target_link_libraries(spg_hardware_test_support PUBLIC PkgConfig::MODBUS Threads::Threads
  PRIVATE spg_warnings)

add_executable(spg_hardware_unit test_modbus_values.cpp test_modbus_devices.cpp
  test_hardware_driver.cpp test_network_camera.cpp)
target_link_libraries(spg_hardware_unit PRIVATE spg_drivers spg_hardware_test_support
  opencv_imgcodecs GTest::gtest GTest::gtest_main spg_warnings)

gtest_discover_tests(spg_hardware_unit PROPERTIES LABELS unit DISCOVERY_TIMEOUT 60)

# The camera peer (camera_peer/): the mock's physics and the stereo renderer at the pressure of
# the regulator simulator, served as an MJPEG stream over HTTP on loopback (an IP camera).
add_executable(spg-camera-peer camera_peer/camera_peer.cpp)
target_link_libraries(spg-camera-peer PRIVATE spg_drivers spg_hardware_test_support
  opencv_imgcodecs spg_warnings)

add_executable(spg_hardware_supervisor test_supervisor.cpp test_deploy_config.cpp)
target_compile_definitions(spg_hardware_supervisor PRIVATE
  SPG_TEST_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
target_link_libraries(spg_hardware_supervisor PRIVATE spg_server GTest::gtest GTest::gtest_main
  spg_warnings)
gtest_discover_tests(spg_hardware_supervisor PROPERTIES LABELS unit DISCOVERY_TIMEOUT 60)

add_executable(spg_hardware_integration test_spgd_regulator.cpp sim_cell.cpp)
target_compile_definitions(spg_hardware_integration PRIVATE
  SPG_TEST_SPGD="$<TARGET_FILE:spgd>"
  SPG_TEST_PYTHON="${Python3_EXECUTABLE}"
  SPG_TEST_MODBUS_SIM="${CMAKE_CURRENT_SOURCE_DIR}/modbus_regulator_sim.py")
target_link_libraries(spg_hardware_integration PRIVATE spg::test_support spg_client
  GTest::gtest GTest::gtest_main spg_warnings)
add_dependencies(spg_hardware_integration spgd)
gtest_discover_tests(spg_hardware_integration PROPERTIES LABELS integration TIMEOUT 300
  DISCOVERY_TIMEOUT 30)

# FitSPAModel in rig mode: spgd with the regulator simulator and the rig simulator
# (modbus_rig_sim.py: a linear stage and a load cell on the study's raw table), each its own
# process.
add_executable(spg_hardware_rig test_spgd_rig.cpp rig_cell.cpp sim_cell.cpp)
target_compile_definitions(spg_hardware_rig PRIVATE
  SPG_TEST_SPGD="$<TARGET_FILE:spgd>"
  SPG_TEST_PYTHON="${Python3_EXECUTABLE}"
  SPG_TEST_MODBUS_SIM="${CMAKE_CURRENT_SOURCE_DIR}/modbus_regulator_sim.py"
  SPG_TEST_RIG_SIM="${CMAKE_CURRENT_SOURCE_DIR}/modbus_rig_sim.py")
target_link_libraries(spg_hardware_rig PRIVATE spg::test_support spg_client
  GTest::gtest GTest::gtest_main spg_warnings)
add_dependencies(spg_hardware_rig spgd)
gtest_discover_tests(spg_hardware_rig PROPERTIES LABELS integration TIMEOUT 120
  DISCOVERY_TIMEOUT 30)

# Modbus RTU: socat's pseudo-terminal pair as the serial line, the regulator simulator served
# over RTU by pymodbus (modbus_rtu_sim.py) on one end, the driver / spgd on the other.
find_program(SPG_SOCAT socat REQUIRED)
add_executable(spg_hardware_rtu test_spgd_rtu.cpp sim_cell.cpp)
target_compile_definitions(spg_hardware_rtu PRIVATE
  SPG_TEST_SPGD="$<TARGET_FILE:spgd>"
  SPG_TEST_PYTHON="${Python3_EXECUTABLE}"
  SPG_TEST_SOCAT="${SPG_SOCAT}"
  SPG_TEST_MODBUS_SIM="${CMAKE_CURRENT_SOURCE_DIR}/modbus_regulator_sim.py"
  SPG_TEST_RTU_SIM="${CMAKE_CURRENT_SOURCE_DIR}/modbus_rtu_sim.py")
target_link_libraries(spg_hardware_rtu PRIVATE spg::test_support spg_client spg_drivers
  GTest::gtest GTest::gtest_main spg_warnings)
add_dependencies(spg_hardware_rtu spgd)
gtest_discover_tests(spg_hardware_rtu PROPERTIES LABELS integration TIMEOUT 120
  DISCOVERY_TIMEOUT 30)

# spgd with the hardware driver, the regulator simulator and the camera peer (camera_cell.cpp):
# the whole job with the camera in the loop, and a camera lost through the daemon and DDS.
add_executable(spg_hardware_camera test_spgd_camera.cpp test_camera_lost.cpp
  test_regulator_lost_sweep.cpp camera_cell.cpp
  sim_cell.cpp)
target_compile_definitions(spg_hardware_camera PRIVATE
  SPG_TEST_SPGD="$<TARGET_FILE:spgd>"
  SPG_TEST_PYTHON="${Python3_EXECUTABLE}"
  SPG_TEST_MODBUS_SIM="${CMAKE_CURRENT_SOURCE_DIR}/modbus_regulator_sim.py"
  SPG_TEST_CAMERA_PEER="$<TARGET_FILE:spg-camera-peer>"
  SPG_TEST_DDS_CLIENT="$<TARGET_FILE:spg-telemetry>"
  SPG_TEST_DDS_LOOPBACK_XML="${PROJECT_SOURCE_DIR}/deploy/cyclonedds-loopback.xml")
target_link_libraries(spg_hardware_camera PRIVATE spg::test_support spg_dds_test_common spg_client
  GTest::gtest GTest::gtest_main spg_warnings)
add_dependencies(spg_hardware_camera spgd spg-camera-peer spg-telemetry)
gtest_discover_tests(spg_hardware_camera PROPERTIES LABELS integration TIMEOUT 120
  DISCOVERY_TIMEOUT 30)
