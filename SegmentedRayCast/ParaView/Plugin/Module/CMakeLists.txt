# The reader and the representation are wrapped for ParaView's server manager. The pieces'
# helpers and the project's VTK mapper (its own sources, compiled here against ParaView's VTK)
# use the core's types, which the wrappers cannot parse, so they are left out of the wrapping.
set(rendering "${CMAKE_CURRENT_SOURCE_DIR}/../../../Rendering")
# The mapper's sources name their export macro after the main build's library; here they are
# part of this module.
file(WRITE "${CMAKE_CURRENT_BINARY_DIR}/segrc_rendering_export.h"
  "#pragma once\n#include \"SegmentedRayCastParaViewModule.h\"\n"
  "#define SEGRC_RENDERING_EXPORT SEGMENTEDRAYCASTPARAVIEW_EXPORT\n")
vtk_module_add_module(SegmentedRayCast::ParaViewModule
  CLASSES vtkSegmentedRayCastStudyReader vtkSegmentedRayCastRepresentation
  SOURCES vtkSegmentedRayCastPieces.cxx "${rendering}/vtkSegmentedRayCastMapper.cxx"
    "${rendering}/vtkSegmentedRayCastConversions.cxx"
  NOWRAP_HEADERS vtkSegmentedRayCastPieces.h)
vtk_module_include(SegmentedRayCast::ParaViewModule PRIVATE "${rendering}"
  "${CMAKE_CURRENT_BINARY_DIR}")
vtk_module_link(SegmentedRayCast::ParaViewModule PUBLIC SegmentedRayCast::Core
  PRIVATE SegmentedRayCast::Logic)
