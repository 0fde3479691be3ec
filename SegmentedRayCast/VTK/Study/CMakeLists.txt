# The VTK module's library: the study class, and the mapper's header for the wrappers.
vtk_module_add_module(SegmentedRayCast::VTK
  SOURCES vtkSegmentedRayCastStudy.cxx
  HEADERS vtkSegmentedRayCastStudy.h ${PROJECT_SOURCE_DIR}/SegmentedRayCast/Rendering/vtkSegmentedRayCastMapper.h)
vtk_module_link(SegmentedRayCast::VTK PUBLIC segrc_rendering PRIVATE segrc_logic segrc_core)
vtk_module_include(SegmentedRayCast::VTK PUBLIC
  $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}/SegmentedRayCast/Rendering>
  $<BUILD_INTERFACE:${PROJECT_BINARY_DIR}/SegmentedRayCast/Rendering>)
