# spg_grpc_health_proto: grpc.health.v1 messages and service stubs, compiled from Debian's
# grpc-proto (/usr/share/grpc-proto). spgd serves the health service itself on them
# (server/daemon/src/health.hpp: gRPC's default one is a callback service, whose completion queue
# costs every sync call extra polling threads); linking this library also registers
# grpc/health/v1/health.proto in the generated pool, which reflection serves.
find_path(SPG_GRPC_PROTO_ROOT grpc/health/v1/health.proto PATHS /usr/share/grpc-proto
  DOC "Import root of gRPC's own .proto files (Debian package grpc-proto)")
if(NOT SPG_GRPC_PROTO_ROOT)
  message(FATAL_ERROR "grpc/health/v1/health.proto not found: install grpc-proto (deploy/setup.sh)")
endif()
set(SPG_GRPC_PROTO_GEN_DIR ${CMAKE_CURRENT_BINARY_DIR}/gen)
file(MAKE_DIRECTORY ${SPG_GRPC_PROTO_GEN_DIR})
add_library(spg_grpc_health_proto STATIC ${SPG_GRPC_PROTO_ROOT}/grpc/health/v1/health.proto)
# As in spg/v1: compile relative to the import root so the descriptor is "grpc/health/v1/...".
function(spg_grpc_proto_generate)
  set(CMAKE_CURRENT_SOURCE_DIR ${SPG_GRPC_PROTO_ROOT})
  protobuf_generate(TARGET spg_grpc_health_proto LANGUAGE cpp
    IMPORT_DIRS ${SPG_GRPC_PROTO_ROOT} PROTOC_OUT_DIR ${SPG_GRPC_PROTO_GEN_DIR})
  protobuf_generate(TARGET spg_grpc_health_proto LANGUAGE grpc
    PLUGIN protoc-gen-grpc=$<TARGET_FILE:gRPC::grpc_cpp_plugin>
    GENERATE_EXTENSIONS .grpc.pb.h .grpc.pb.cc
    IMPORT_DIRS ${SPG_GRPC_PROTO_ROOT} PROTOC_OUT_DIR ${SPG_GRPC_PROTO_GEN_DIR})
endfunction()
spg_grpc_proto_generate()
target_include_directories(spg_grpc_health_proto PUBLIC ${SPG_GRPC_PROTO_GEN_DIR})
target_link_libraries(spg_grpc_health_proto PUBLIC protobuf::libprotobuf gRPC::grpc++)
set_target_properties(spg_grpc_health_proto PROPERTIES POSITION_INDEPENDENT_CODE ON)
set(SPG_GRPC_HEALTH_PROTO ${SPG_GRPC_PROTO_ROOT}/grpc/health/v1/health.proto CACHE INTERNAL
  "gRPC's health.proto (for clients that generate their own stubs)")

# spg_grpc_reflection_v1_proto: grpc.reflection.v1 (messages and service stubs) from grpc-proto.
# Debian 12's gRPC 1.51 serves only v1alpha (libgrpc++_reflection); spgd serves v1 itself
# (server/daemon/src/reflection_v1.cpp).
add_library(spg_grpc_reflection_v1_proto STATIC
  ${SPG_GRPC_PROTO_ROOT}/grpc/reflection/v1/reflection.proto)
function(spg_grpc_reflection_generate)
  set(CMAKE_CURRENT_SOURCE_DIR ${SPG_GRPC_PROTO_ROOT})
  protobuf_generate(TARGET spg_grpc_reflection_v1_proto LANGUAGE cpp
    IMPORT_DIRS ${SPG_GRPC_PROTO_ROOT} PROTOC_OUT_DIR ${SPG_GRPC_PROTO_GEN_DIR})
  protobuf_generate(TARGET spg_grpc_reflection_v1_proto LANGUAGE grpc
    PLUGIN protoc-gen-grpc=$<TARGET_FILE:gRPC::grpc_cpp_plugin>
    GENERATE_EXTENSIONS .grpc.pb.h .grpc.pb.cc
    IMPORT_DIRS ${SPG_GRPC_PROTO_ROOT} PROTOC_OUT_DIR ${SPG_GRPC_PROTO_GEN_DIR})
endfunction()
spg_grpc_reflection_generate()
target_include_directories(spg_grpc_reflection_v1_proto PUBLIC ${SPG_GRPC_PROTO_GEN_DIR})
target_link_libraries(spg_grpc_reflection_v1_proto PUBLIC protobuf::libprotobuf gRPC::grpc++)
set_target_properties(spg_grpc_reflection_v1_proto PROPERTIES POSITION_INDEPENDENT_CODE ON)
