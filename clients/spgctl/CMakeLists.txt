# spgctl: every RPC of spgd from the shell. The commands live in spgctl_lib so that the unit tests
# (tests/clients) run the parser and the printers in-process.
add_library(spgctl_lib STATIC
  app.cpp output.cpp format.cpp plot.cpp progress.cpp errors.cpp
  cmd_system.cpp cmd_model.cpp cmd_sense.cpp cmd_grasp.cpp cmd_templates.cpp cmd_plot.cpp
  cmd_camera.cpp cmd_lease.cpp)
add_library(spg::spgctl_lib ALIAS spgctl_lib)
target_include_directories(spgctl_lib PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(spgctl_lib PUBLIC spg_client CLI11::CLI11 PRIVATE spg_warnings)

add_executable(spgctl main.cpp)
target_link_libraries(spgctl PRIVATE spgctl_lib spg_warnings)
install(TARGETS spgctl RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR} COMPONENT runtime)
