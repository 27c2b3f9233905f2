# clients/: C++ client library, spgctl, the telemetry watcher and the Python example.
add_subdirectory(lib)
add_subdirectory(spgctl)
add_subdirectory(telemetry)
add_subdirectory(python)
