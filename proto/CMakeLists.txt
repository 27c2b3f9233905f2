# proto/: the gRPC API (spg/v1, versioned package whose folder mirrors it) and the DDS IDL with its
# generated types (dds/; the hand-written DDS runtime is the top-level dds/); grpc/: gRPC's own
# health.proto from Debian's grpc-proto, compiled so that reflection can describe the service.
foreach(sub spg/v1 grpc dds)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${sub}/CMakeLists.txt)
    add_subdirectory(${sub})
  endif()
endforeach()
