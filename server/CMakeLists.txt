# server/: the daemon, in layers (docs/architecture.md):
#   wire      spg.v1 <-> core/domain value types
#   storage   SQLite, domain records in its API
#   domain    the protobuf-free domain service (Controller)
#   api       gRPC handlers, request converters, the one exception -> status mapping
#   telemetry the DDS publisher
#   daemon    spgd: configuration, assembly, signals, main()
#   access    roles, hashed tokens and the control lease (protobuf-free)
add_subdirectory(domain)
add_subdirectory(access)
add_subdirectory(wire)
add_subdirectory(storage)
add_subdirectory(api)
add_subdirectory(telemetry)
add_subdirectory(daemon)
