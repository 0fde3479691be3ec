# The host: a module loader and the host's command line (a static library, also used by the
# tests), and the viewer program.
add_library(segrc_host STATIC ModuleLoader.cxx ModuleLoader.h HostCommandLine.cxx HostCommandLine.h)
target_include_directories(segrc_host PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(segrc_host PUBLIC segrc_plugin_api segrc_options ${CMAKE_DL_LIBS}
  PRIVATE segrc_warnings segrc_sanitizers)

# The viewer knows the modules' interface only: VTK and the host (its loader and its command
# line, read by the programs' option parser), never the logic or the CLI.
add_executable(segrc_viewer SegmentedRayCastViewer.cxx)
target_link_libraries(segrc_viewer PRIVATE segrc_host VTK::RenderingCore
  VTK::InteractionStyle VTK::IOImage VTK::RenderingOpenGL2 VTK::RenderingVolumeOpenGL2 VTK::RenderingFreeType
  segrc_vtk_warnings segrc_sanitizers)
vtk_module_autoinit(TARGETS segrc_viewer MODULES VTK::RenderingOpenGL2 VTK::RenderingVolumeOpenGL2
  VTK::RenderingFreeType VTK::InteractionStyle)
target_compile_definitions(segrc_viewer PRIVATE SEGRC_VERSION="${PROJECT_VERSION}")
add_dependencies(segrc_viewer segrc_module)
install(TARGETS segrc_viewer RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
