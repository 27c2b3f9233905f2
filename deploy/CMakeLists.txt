# What a machine running spgd gets from `cmake --install` (component runtime) and the .deb
# (cmake/packaging.cmake): the systemd unit and the default configuration beside its DDS configs
# (install_runtime.cmake: their paths follow the install's prefix), and the docs.
install(CODE "set(SPG_DEPLOY_DIR \"${CMAKE_CURRENT_SOURCE_DIR}\")
  set(SPG_SYSTEMD_UNIT_DIR \"${SPG_SYSTEMD_UNIT_DIR}\")
  include(\"${CMAKE_CURRENT_SOURCE_DIR}/install_runtime.cmake\")" COMPONENT runtime)
install(DIRECTORY ${PROJECT_SOURCE_DIR}/docs/ DESTINATION ${CMAKE_INSTALL_DOCDIR}
        COMPONENT runtime FILES_MATCHING PATTERN "*.md")
install(FILES ${PROJECT_SOURCE_DIR}/README.md DESTINATION ${CMAKE_INSTALL_DOCDIR}
        COMPONENT runtime)
