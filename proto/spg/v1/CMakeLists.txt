# spg_proto: the generated C++ messages and gRPC stubs of package spg.v1, and our wire-compatible
# copies of google.rpc.Status / ErrorInfo / BadRequest (proto/google/rpc; no project warnings).
get_filename_component(SPG_PROTO_IMPORT_ROOT ${CMAKE_CURRENT_SOURCE_DIR}/../.. ABSOLUTE)
set(SPG_PROTO_FILES
  ${CMAKE_CURRENT_SOURCE_DIR}/error.proto
  ${CMAKE_CURRENT_SOURCE_DIR}/model.proto
  ${CMAKE_CURRENT_SOURCE_DIR}/profile.proto
  ${CMAKE_CURRENT_SOURCE_DIR}/progress.proto
  ${CMAKE_CURRENT_SOURCE_DIR}/camera.proto
  ${CMAKE_CURRENT_SOURCE_DIR}/lease.proto
  ${CMAKE_CURRENT_SOURCE_DIR}/gripper.proto
  ${SPG_PROTO_IMPORT_ROOT}/google/rpc/status.proto
  ${SPG_PROTO_IMPORT_ROOT}/google/rpc/error_details.proto)

add_library(spg_proto STATIC ${SPG_PROTO_FILES})
add_library(spg::proto ALIAS spg_proto)
set(SPG_PROTO_GEN_DIR ${CMAKE_CURRENT_BINARY_DIR}/gen)
file(MAKE_DIRECTORY ${SPG_PROTO_GEN_DIR})
# CMake 3.25's protobuf_generate puts -I ${CMAKE_CURRENT_SOURCE_DIR} first and derives the output
# sub-folder from it. The files must be compiled relative to proto/ (so that "spg/v1/model.proto" is
# one file, whoever imports it, and the descriptors carry their package path), so run it in a
# function scope whose CMAKE_CURRENT_SOURCE_DIR is proto/.
function(spg_proto_generate)
  set(CMAKE_CURRENT_SOURCE_DIR ${SPG_PROTO_IMPORT_ROOT})
  protobuf_generate(TARGET spg_proto LANGUAGE cpp
    IMPORT_DIRS ${SPG_PROTO_IMPORT_ROOT}
    PROTOC_OUT_DIR ${SPG_PROTO_GEN_DIR})
  protobuf_generate(TARGET spg_proto LANGUAGE grpc
    PLUGIN protoc-gen-grpc=$<TARGET_FILE:gRPC::grpc_cpp_plugin>
    GENERATE_EXTENSIONS .grpc.pb.h .grpc.pb.cc
    IMPORT_DIRS ${SPG_PROTO_IMPORT_ROOT}
    PROTOC_OUT_DIR ${SPG_PROTO_GEN_DIR})
endfunction()
spg_proto_generate()
target_include_directories(spg_proto PUBLIC
  $<BUILD_INTERFACE:${SPG_PROTO_GEN_DIR}> $<BUILD_INTERFACE:${SPG_PROTO_IMPORT_ROOT}>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
# The generated headers include protobuf's and gRPC's (the stubs), so both are public.
target_link_libraries(spg_proto PUBLIC protobuf::libprotobuf gRPC::grpc++)
set_target_properties(spg_proto PROPERTIES POSITION_INDEPENDENT_CODE ON EXPORT_NAME proto)

# Installed with the client library's package (clients/lib exports it as spg::proto): the library,
# the generated headers under include/<package path> (spg/v1, google/rpc), the .proto files under
# share/spg/proto/<package path>.
install(TARGETS spg_proto EXPORT spgTargets ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR} COMPONENT dev)
foreach(proto ${SPG_PROTO_FILES})
  file(RELATIVE_PATH rel ${SPG_PROTO_IMPORT_ROOT} ${proto})
  get_filename_component(dir ${rel} DIRECTORY)
  get_filename_component(stem ${rel} NAME_WE)
  # Every file gets both (protobuf_generate runs the gRPC plugin on all of them).
  set(headers ${SPG_PROTO_GEN_DIR}/${dir}/${stem}.pb.h ${SPG_PROTO_GEN_DIR}/${dir}/${stem}.grpc.pb.h)
  install(FILES ${headers} DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/${dir} COMPONENT dev)
  install(FILES ${proto} DESTINATION ${CMAKE_INSTALL_DATADIR}/spg/proto/${dir} COMPONENT dev)
endforeach()

# For clients that generate their own stubs (e.g. Python): where the .proto files live.
set(SPG_PROTO_ROOT ${SPG_PROTO_IMPORT_ROOT} CACHE INTERNAL "Import root of the spg .proto files")
set(SPG_PROTO_FILES ${SPG_PROTO_FILES} CACHE INTERNAL "The spg.v1 .proto files")
