# spg_access: who may call what, protobuf-free: roles, the hashed token store (SHA-256 from
# OpenSSL's libcrypto) and the control lease (an injected clock). server/api maps calls onto it.
add_library(spg_access STATIC src/roles.cpp src/tokens.cpp src/lease.cpp)
add_library(spg::access ALIAS spg_access)
target_include_directories(spg_access PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(spg_access PUBLIC spg_core PRIVATE OpenSSL::Crypto spdlog::spdlog spg_warnings)
set_target_properties(spg_access PROPERTIES POSITION_INDEPENDENT_CODE ON)
