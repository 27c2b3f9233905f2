# Python stubs of spg.v1 for the example, generated at build time into the build tree with Debian's
# protoc and grpc_python_plugin (python3-grpcio / python3-protobuf run them).
if(NOT SPG_PROTO_FILES OR NOT SPG_PROTO_ROOT)
  message(FATAL_ERROR "clients/python: proto/spg/v1 must set SPG_PROTO_FILES and SPG_PROTO_ROOT")
endif()
find_program(SPG_PROTOC protoc REQUIRED)
find_program(SPG_GRPC_PYTHON_PLUGIN grpc_python_plugin REQUIRED)

set(SPG_PYTHON_STUBS_DIR ${CMAKE_CURRENT_BINARY_DIR}/stubs CACHE INTERNAL
    "Generated Python modules of spg.v1 (put on PYTHONPATH)")
set(outputs)
set(relative)
foreach(proto ${SPG_PROTO_FILES})
  file(RELATIVE_PATH rel ${SPG_PROTO_ROOT} ${proto})
  string(REGEX REPLACE "\\.proto$" "" stem ${rel})
  list(APPEND outputs ${SPG_PYTHON_STUBS_DIR}/${stem}_pb2.py
                      ${SPG_PYTHON_STUBS_DIR}/${stem}_pb2_grpc.py)
  list(APPEND relative ${rel})
endforeach()
add_custom_command(
  OUTPUT ${outputs}
  COMMAND ${CMAKE_COMMAND} -E make_directory ${SPG_PYTHON_STUBS_DIR}
  COMMAND ${SPG_PROTOC} -I ${SPG_PROTO_ROOT}
          --python_out=${SPG_PYTHON_STUBS_DIR} --grpc_python_out=${SPG_PYTHON_STUBS_DIR}
          --plugin=protoc-gen-grpc_python=${SPG_GRPC_PYTHON_PLUGIN}
          ${relative}
  DEPENDS ${SPG_PROTO_FILES}
  WORKING_DIRECTORY ${SPG_PROTO_ROOT}
  COMMENT "Generating the spg.v1 Python stubs"
  VERBATIM)
add_custom_target(spg_python_stubs ALL DEPENDS ${outputs})
