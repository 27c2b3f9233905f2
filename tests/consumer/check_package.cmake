# CTest script (tests/CMakeLists.txt, package.consumer): installs the build SPG_BUILD_DIR into a
# scratch prefix, configures and builds this consumer project against that prefix only, runs it.
# Fails on any step.
foreach(var SPG_BUILD_DIR SPG_CONSUMER_SOURCE SPG_SCRATCH SPG_GENERATOR)
  if(NOT ${var})
    message(FATAL_ERROR "check_package.cmake: -D${var}=... is required")
  endif()
endforeach()

function(run what)
  execute_process(COMMAND ${ARGN} RESULT_VARIABLE rc)
  if(NOT rc EQUAL 0)
    message(FATAL_ERROR "package.consumer: ${what} failed (${rc})")
  endif()
endfunction()

set(prefix ${SPG_SCRATCH}/prefix)
set(build ${SPG_SCRATCH}/build)
file(REMOVE_RECURSE ${SPG_SCRATCH})

# The dev component only: the runtime one installs /etc/spgd (absolute for a /usr prefix).
run("cmake --install" ${CMAKE_COMMAND} --install ${SPG_BUILD_DIR} --prefix ${prefix}
    --component dev)
# The same build type and sanitizers as the installed library (a sanitized archive needs its
# runtime at link time). No package registry: the prefix is the only place spg can come from.
set(flags "")
if(SPG_SANITIZE)
  set(flags "-fsanitize=${SPG_SANITIZE}")
endif()
run("configuring the consumer" ${CMAKE_COMMAND} -S ${SPG_CONSUMER_SOURCE} -B ${build}
    -G ${SPG_GENERATOR} -DCMAKE_BUILD_TYPE=${SPG_BUILD_TYPE} -DCMAKE_PREFIX_PATH=${prefix}
    -DCMAKE_CXX_FLAGS=${flags} -DCMAKE_EXE_LINKER_FLAGS=${flags}
    -DCMAKE_FIND_USE_PACKAGE_REGISTRY=OFF -DCMAKE_FIND_USE_SYSTEM_PACKAGE_REGISTRY=OFF)

file(STRINGS ${build}/CMakeCache.txt spg_dir REGEX "^spg_DIR:")
string(FIND "${spg_dir}" "${prefix}/" at)
if(NOT at GREATER 0)
  message(FATAL_ERROR "package.consumer: spg was not found in ${prefix}: ${spg_dir}")
endif()

run("building the consumer" ${CMAKE_COMMAND} --build ${build})
run("running the consumer" ${build}/spg_consumer)
