# spg_storage: SQLite storage of models, profiles, templates and the operation log. Its API speaks
# the domain's records; the rows hold spg.v1 messages (through spg_wire). One writer thread writes
# the operation-log rows of dry runs behind the call (src/operation_queue.hpp).
add_library(spg_storage STATIC src/storage.cpp src/operation_queue.cpp)
add_library(spg::storage ALIAS spg_storage)
target_include_directories(spg_storage PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(spg_storage PUBLIC spg_domain_types
  PRIVATE spg_wire spg_warnings SQLite::SQLite3 spdlog::spdlog Threads::Threads)
set_target_properties(spg_storage PROPERTIES POSITION_INDEPENDENT_CODE ON)
