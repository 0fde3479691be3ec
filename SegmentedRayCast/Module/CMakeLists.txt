# The loadable module: a MODULE library that hosts open with dlopen from a module search path.
# It is the one target that links the study (logic and mapper) and the widgets together.
set(SEGRC_MODULE_DIR ${PROJECT_BINARY_DIR}/lib/segrc-modules CACHE INTERNAL "where the module is built")
add_library(segrc_module MODULE SegmentedRayCastModule.cxx SegmentedRayCastModule.h
  SegmentedRayCastModuleQa.cxx SegmentedRayCastModuleTesting.h SegmentedRayCastPluginAPI.h)
set_target_properties(segrc_module PROPERTIES OUTPUT_NAME SegmentedRayCastModule
  LIBRARY_OUTPUT_DIRECTORY ${SEGRC_MODULE_DIR} INSTALL_RPATH "$ORIGIN/..")
target_include_directories(segrc_module PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(segrc_module PRIVATE SegmentedRayCast::VTK segrc_logic segrc_widgets segrc_rendering segrc_core
  segrc_options VTK::RenderingCore VTK::RenderingVolume VTK::RenderingOpenGL2 VTK::RenderingVolumeOpenGL2 VTK::RenderingFreeType
  VTK::InteractionStyle segrc_vtk_warnings segrc_sanitizers)
vtk_module_autoinit(TARGETS segrc_module MODULES VTK::RenderingOpenGL2 VTK::RenderingVolumeOpenGL2
  VTK::RenderingFreeType VTK::InteractionStyle)
install(TARGETS segrc_module LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR}/segrc-modules)

# An interface header-only target for hosts.
add_library(segrc_plugin_api INTERFACE)
target_include_directories(segrc_plugin_api INTERFACE ${CMAKE_CURRENT_SOURCE_DIR})
