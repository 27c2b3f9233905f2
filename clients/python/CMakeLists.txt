# The Python client package spg_client (pyproject.toml, setup.py), built at build time into the
# build tree with Debian's setuptools, protoc and grpc_python_plugin: <build>/clients/python/package
# holds spg_client/, spg/v1/*_pb2*.py and google/rpc/*_pb2.py (put it on PYTHONPATH; the example
# and the tests do). `python3 -m pip install --no-build-isolation --no-index clients/python`
# installs the same package.
if(NOT SPG_PROTO_FILES OR NOT SPG_PROTO_ROOT OR NOT Python3_EXECUTABLE)
  message(FATAL_ERROR "clients/python: needs SPG_PROTO_FILES, SPG_PROTO_ROOT (proto/spg/v1) and Python3")
endif()
find_program(SPG_PROTOC protoc REQUIRED)
find_program(SPG_GRPC_PYTHON_PLUGIN grpc_python_plugin REQUIRED)

set(SPG_PYTHON_PACKAGE_DIR ${CMAKE_CURRENT_BINARY_DIR}/package CACHE INTERNAL
    "Built spg_client package with its generated modules (put on PYTHONPATH)")
# Older name, kept for the tests that pass it as --stubs.
set(SPG_PYTHON_STUBS_DIR ${SPG_PYTHON_PACKAGE_DIR} CACHE INTERNAL
    "Generated Python modules of spg.v1 (put on PYTHONPATH)")
file(GLOB SPG_PYTHON_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/spg_client/*.py)
set(stamp ${CMAKE_CURRENT_BINARY_DIR}/package.stamp)
add_custom_command(
  OUTPUT ${stamp}
  COMMAND ${CMAKE_COMMAND} -E rm -rf ${SPG_PYTHON_PACKAGE_DIR}
  COMMAND ${CMAKE_COMMAND} -E env SPG_PROTO_ROOT=${SPG_PROTO_ROOT} SPG_PROTOC=${SPG_PROTOC}
          SPG_GRPC_PYTHON_PLUGIN=${SPG_GRPC_PYTHON_PLUGIN} PYTHONDONTWRITEBYTECODE=1
          ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/setup.py -q
          build_py --build-lib ${SPG_PYTHON_PACKAGE_DIR}
  COMMAND ${CMAKE_COMMAND} -E touch ${stamp}
  DEPENDS ${SPG_PROTO_FILES} ${SPG_PYTHON_SOURCES} ${CMAKE_CURRENT_SOURCE_DIR}/setup.py
          ${CMAKE_CURRENT_SOURCE_DIR}/pyproject.toml
  WORKING_DIRECTORY ${CMAKE_CURRENT_SOURCE_DIR}
  COMMENT "Building the spg_client Python package (setup.py build_py)"
  VERBATIM)
add_custom_target(spg_python_stubs ALL DEPENDS ${stamp})
