# segrc_rendering: the VTK render delegate. Core + VTK rendering; it never sees ITK or Logic.
set(headers vtkSegmentedRayCastConversions.h vtkSegmentedRayCastMapper.h)
add_library(segrc_rendering SHARED vtkSegmentedRayCastConversions.cxx vtkSegmentedRayCastMapper.cxx ${headers})
add_library(SegmentedRayCast::Rendering ALIAS segrc_rendering)
set_target_properties(segrc_rendering PROPERTIES EXPORT_NAME Rendering OUTPUT_NAME SegmentedRayCastRendering
  VERSION ${PROJECT_VERSION} SOVERSION ${PROJECT_VERSION_MAJOR})
generate_export_header(segrc_rendering BASE_NAME segrc_rendering)
target_include_directories(segrc_rendering PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}>
  $<BUILD_INTERFACE:${CMAKE_CURRENT_BINARY_DIR}>)
target_link_libraries(segrc_rendering PUBLIC segrc_core VTK::RenderingCore VTK::RenderingVolume
  PRIVATE VTK::RenderingOpenGL2 VTK::RenderingVolumeOpenGL2 segrc_vtk_warnings segrc_sanitizers)
