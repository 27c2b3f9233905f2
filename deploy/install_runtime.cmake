# Install-time part of the runtime component (deploy/CMakeLists.txt): the systemd unit and the
# configuration, whose paths depend on the prefix of *this* install (CMAKE_INSTALL_PREFIX here is
# /usr for the .deb that CPack builds, whatever the build was configured with). A /usr prefix puts
# the configuration in /etc (the FHS rule), any other prefix in <prefix>/etc.
if(CMAKE_INSTALL_PREFIX STREQUAL "/usr")
  set(etc /etc)
else()
  set(etc ${CMAKE_INSTALL_PREFIX}/etc)
endif()
set(root "$ENV{DESTDIR}")  # file(WRITE) needs it spelled out; file(INSTALL) applies it itself

# The unit in the source tree is written for a manual install under /usr/local.
file(READ ${SPG_DEPLOY_DIR}/spgd.service unit)
string(REPLACE "/usr/local/bin/" "${CMAKE_INSTALL_PREFIX}/bin/" unit "${unit}")
string(REPLACE "/usr/local/share/doc/spg/" "${CMAKE_INSTALL_PREFIX}/share/doc/spg/" unit "${unit}")
string(REPLACE " /etc/spgd/" " ${etc}/spgd/" unit "${unit}")
set(unit_file "${root}${CMAKE_INSTALL_PREFIX}/${SPG_SYSTEMD_UNIT_DIR}/spgd.service")
message(STATUS "Installing: ${unit_file}")
file(WRITE "${unit_file}" "${unit}")

file(INSTALL ${SPG_DEPLOY_DIR}/spgd.yaml ${SPG_DEPLOY_DIR}/cyclonedds-loopback.xml
     ${SPG_DEPLOY_DIR}/cyclonedds-cell-example.xml DESTINATION "${etc}/spgd")
