# segrc_rendering: the VTK render delegate. Core + VTK rendering; it never sees ITK or Logic.
segrc_add_library(segrc_rendering NAME Rendering
  SOURCES vtkSegmentedRayCastConversions.cxx vtkSegmentedRayCastMapper.cxx
  HEADERS vtkSegmentedRayCastConversions.h vtkSegmentedRayCastMapper.h)
target_link_libraries(segrc_rendering PUBLIC segrc_core VTK::RenderingCore VTK::RenderingVolume
  PRIVATE VTK::RenderingOpenGL2 VTK::RenderingVolumeOpenGL2 segrc_vtk_warnings)
# Installed for the module, the viewer and the Python package (not exported: a consumer of the
# package links Core and Logic, which need no VTK).
install(TARGETS segrc_rendering LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR})
