# A stand-alone consumer of the installed spg package (tests/CMakeLists.txt: package.consumer).
cmake_minimum_required(VERSION 3.25)
project(spg_consumer LANGUAGES CXX)
set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)

find_package(spg 0.1 CONFIG REQUIRED)
message(STATUS "spg ${spg_VERSION} from ${spg_DIR}")

add_executable(spg_consumer main.cpp)
target_link_libraries(spg_consumer PRIVATE spg::client)
