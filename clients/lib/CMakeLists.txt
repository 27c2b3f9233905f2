# spg_client: C++ client library of the spg.v1 Gripper service (deadline on every call).
add_library(spg_client STATIC src/client.cpp src/stream.cpp src/status_names.cpp)
add_library(spg::client ALIAS spg_client)
target_include_directories(spg_client PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
# The messages are part of the interface; the stub and channel are not.
target_link_libraries(spg_client PUBLIC spg::proto PRIVATE $<BUILD_INTERFACE:spg::warnings>)
set_target_properties(spg_client PROPERTIES EXPORT_NAME client)

# The installed CMake package `spg`: find_package(spg CONFIG) gives spg::client (and spg::proto,
# the generated spg.v1 code it depends on, installed by proto/spg/v1). Test: package.consumer.
include(CMakePackageConfigHelpers)
set(SPG_CMAKE_DIR ${CMAKE_INSTALL_LIBDIR}/cmake/spg)
install(TARGETS spg_client EXPORT spgTargets ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
  COMPONENT dev)
install(DIRECTORY include/ DESTINATION ${CMAKE_INSTALL_INCLUDEDIR} COMPONENT dev)
install(EXPORT spgTargets NAMESPACE spg:: DESTINATION ${SPG_CMAKE_DIR} COMPONENT dev)
configure_package_config_file(cmake/spgConfig.cmake.in ${CMAKE_CURRENT_BINARY_DIR}/spgConfig.cmake
  INSTALL_DESTINATION ${SPG_CMAKE_DIR})
write_basic_package_version_file(${CMAKE_CURRENT_BINARY_DIR}/spgConfigVersion.cmake
  COMPATIBILITY SameMinorVersion)
install(FILES ${CMAKE_CURRENT_BINARY_DIR}/spgConfig.cmake
              ${CMAKE_CURRENT_BINARY_DIR}/spgConfigVersion.cmake
        DESTINATION ${SPG_CMAKE_DIR} COMPONENT dev)
