# proto/: the gRPC API (spg/v1, versioned package whose folder mirrors it) and the DDS IDL with its
# generated types (dds/; the hand-written DDS runtime is the top-level dds/).
add_subdirectory(spg/v1)
add_subdirectory(dds)
