# Debian packages by CPack (`cpack -G DEB` in a build folder; test: package.deb). Two packages from
# the install components: `spg` (component runtime: spgd, spgctl, spg-telemetry, the systemd unit,
# /etc/spgd, docs) and `spg-dev` (component dev: the client library, the generated spg.v1 headers,
# the .proto files and the CMake package). Library dependencies come from dpkg-shlibdeps, so they
# name exactly the Debian 12 packages the binaries link.
set(CPACK_GENERATOR DEB)
set(CPACK_PACKAGE_NAME spg)
set(CPACK_PACKAGE_VENDOR "spg project")
set(CPACK_PACKAGE_CONTACT "spg maintainers <maintainers@spg.invalid>")
set(CPACK_PACKAGE_DESCRIPTION_SUMMARY "${PROJECT_DESCRIPTION}")
set(CPACK_PACKAGING_INSTALL_PREFIX /usr)
# Install with CMAKE_INSTALL_PREFIX=/usr into a DESTDIR staging folder (not a staging prefix), so
# that the paths written at install time (deploy/install_runtime.cmake) are the installed ones.
set(CPACK_SET_DESTDIR ON)
set(CPACK_INSTALL_PREFIX /usr)
set(CPACK_STRIP_FILES ON)
set(CPACK_DEB_COMPONENT_INSTALL ON)
set(CPACK_COMPONENTS_ALL runtime dev)
set(CPACK_DEBIAN_FILE_NAME DEB-DEFAULT)
set(CPACK_DEBIAN_COMPRESSION_TYPE gzip)
set(CPACK_DEBIAN_PACKAGE_SECTION misc)
set(CPACK_DEBIAN_RUNTIME_PACKAGE_NAME spg)
set(CPACK_DEBIAN_RUNTIME_PACKAGE_SECTION misc)
set(CPACK_DEBIAN_RUNTIME_PACKAGE_SHLIBDEPS ON)
# The shipped configuration is the admin's to edit: dpkg keeps local changes on upgrade.
set(CPACK_DEBIAN_RUNTIME_PACKAGE_CONTROL_EXTRA ${CMAKE_CURRENT_LIST_DIR}/deb/conffiles)
set(CPACK_DEBIAN_DEV_PACKAGE_NAME spg-dev)
set(CPACK_DEBIAN_DEV_PACKAGE_SECTION libdevel)
set(CPACK_DEBIAN_DEV_PACKAGE_DEPENDS "libgrpc++-dev, libprotobuf-dev, protobuf-compiler-grpc")
set(CPACK_COMPONENT_RUNTIME_DESCRIPTION
    "spgd (the gripper daemon: gRPC API, DDS telemetry, SQLite storage, mock/replay drivers), spgctl and spg-telemetry")
set(CPACK_COMPONENT_DEV_DESCRIPTION
    "C++ client library of spgd's spg.v1 API, with its headers, .proto files and CMake package")
include(CPack)
