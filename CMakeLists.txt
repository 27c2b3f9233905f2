cmake_minimum_required(VERSION 3.25)
project(spg VERSION 0.1.0 DESCRIPTION "Stiffness-aware soft pneumatic gripper service" LANGUAGES C CXX)

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
include(GNUInstallDirs)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE RelWithDebInfo CACHE STRING "Build type" FORCE)
endif()

option(SPG_WERROR "Treat compiler warnings as errors" OFF)
option(SPG_BUILD_TESTS "Build the test suite" ON)
option(SPG_BUILD_BENCHMARKS "Build the benchmarks" ON)
set(SPG_SANITIZE "" CACHE STRING "Sanitizers to build with: '', 'address,undefined' or 'thread'")
# Fuzz build (preset `fuzz`, clang): the libraries below the daemon and the libFuzzer targets in
# tests/fuzz and tests/fuzz_requests; no DDS, daemon or clients. docs/fuzzing.md.
option(SPG_FUZZ "Build the libFuzzer targets (clang) instead of the product" OFF)

# Warnings for our own targets only (generated code is compiled without them).
add_library(spg_warnings INTERFACE)
add_library(spg::warnings ALIAS spg_warnings)
target_compile_options(spg_warnings INTERFACE -Wall -Wextra -Wpedantic -Wshadow -Wconversion
  -Wno-sign-conversion -Wnon-virtual-dtor -Woverloaded-virtual)
if(SPG_WERROR)
  target_compile_options(spg_warnings INTERFACE -Werror)
endif()

if(SPG_SANITIZE)
  add_compile_options(-fsanitize=${SPG_SANITIZE} -fno-omit-frame-pointer)
  add_link_options(-fsanitize=${SPG_SANITIZE})
endif()
if(SPG_FUZZ)
  if(NOT CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
    message(FATAL_ERROR "SPG_FUZZ needs clang (libFuzzer): use the 'fuzz' preset")
  endif()
  # Libraries get coverage instrumentation; the targets link the libFuzzer main (tests/fuzz).
  # Any UB report aborts; libstdc++'s checked operator[] turns out-of-bounds into a report.
  add_compile_options(-fsanitize=fuzzer-no-link,address,undefined -fno-sanitize-recover=all
    -fno-omit-frame-pointer -D_GLIBCXX_ASSERTIONS)
  add_link_options(-fsanitize=address,undefined)
endif()

# Every dependency comes from Debian 12 packages (deploy/setup.sh).
find_package(Threads REQUIRED)
find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(OpenCV 4 REQUIRED COMPONENTS core imgproc calib3d aruco imgcodecs videoio)
find_package(yaml-cpp REQUIRED)
find_package(Protobuf REQUIRED)         # module mode: Debian 12's CONFIG files are incomplete
find_package(gRPC CONFIG REQUIRED)
find_package(spdlog REQUIRED)
find_package(SQLite3 REQUIRED)
find_package(OpenSSL REQUIRED COMPONENTS Crypto)  # SHA-256 of tokens, lease ids (server/access)
find_package(PkgConfig REQUIRED)
pkg_check_modules(MODBUS REQUIRED IMPORTED_TARGET libmodbus)  # the hardware driver's Modbus devices
if(NOT SPG_FUZZ)
  find_package(CycloneDDS REQUIRED)
  find_package(CLI11 REQUIRED)
  # Debian's interpreter: python3-grpcio and python3-protobuf are installed for it.
  set(Python3_EXECUTABLE /usr/bin/python3 CACHE FILEPATH "Python with Debian's grpcio")
  find_package(Python3 COMPONENTS Interpreter)
endif()

add_subdirectory(core)
add_subdirectory(drivers)
add_subdirectory(procedures)
if(SPG_FUZZ)
  # The parsers (tests/fuzz) and one gRPC request into the service's handlers (tests/fuzz_requests,
  # on the libraries below the daemon: no DDS, daemon or clients). fuzz_requests first: tests/fuzz
  # collects every target into `spg_fuzz`.
  add_subdirectory(proto/spg/v1)
  foreach(part domain wire storage access api)
    add_subdirectory(server/${part})
  endforeach()
  add_subdirectory(tests/fuzz_requests)
  add_subdirectory(tests/fuzz)
  return()
endif()
add_subdirectory(proto)
add_subdirectory(dds)
add_subdirectory(server)
add_subdirectory(clients)
# Installed beside the binaries: systemd unit, configuration, docs; then the .deb packages.
set(SPG_SYSTEMD_UNIT_DIR lib/systemd/system CACHE PATH "systemd unit folder, under the prefix")
add_subdirectory(deploy)
include(cmake/packaging.cmake)

if(SPG_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
