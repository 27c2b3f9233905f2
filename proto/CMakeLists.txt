# proto/: the gRPC API (spg/v1, versioned package whose folder mirrors it) and the DDS IDL with its
# generated types (dds/; the hand-written DDS runtime is the top-level dds/); grpc/: gRPC's own
# health.proto from Debian's grpc-proto, compiled so that reflection can describe the service.
add_subdirectory(spg/v1)
add_subdirectory(grpc)
add_subdirectory(dds)
