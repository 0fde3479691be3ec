# segrc_rendering: the VTK render delegate. Core + VTK rendering; it never sees ITK or Logic.
segrc_add_library(segrc_rendering NAME Rendering INSTALL EXPORT SegmentedRayCastVTKTargets
  SOURCES vtkSegmentedRayCastConversions.cxx vtkSegmentedRayCastMapper.cxx
  HEADERS vtkSegmentedRayCastConversions.h vtkSegmentedRayCastMapper.h)
target_link_libraries(segrc_rendering PUBLIC segrc_core VTK::RenderingCore VTK::RenderingVolume
  PRIVATE VTK::RenderingOpenGL2 VTK::RenderingVolumeOpenGL2 segrc_vtk_warnings)
# Exported as the package's Rendering component (find_package(SegmentedRayCast COMPONENTS
# Rendering) finds VTK for it); Core and Logic alone need no VTK.
