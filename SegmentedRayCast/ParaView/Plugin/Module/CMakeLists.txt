# The reader and the representation are wrapped for ParaView's server manager. The pieces'
# helpers and the project's VTK mapper use the core's types, which the wrappers cannot parse, so
# they are left out of the wrapping.
#
# The mapper, and the conversions it calls, are the project's Rendering sources compiled here a
# second time, against ParaView's VTK 9.2: they take VTK objects (vtkRenderer, vtkCamera,
# vtkImageData), and the installed SegmentedRayCast::Rendering is built against Debian's VTK
# 9.1, which cannot be loaded beside ParaView's in one process. The dependency graph names these
# two files as the only sources compiled by two targets (its shared-source lines); nothing else
# is compiled twice: the core and the logic come from the installed package.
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
# The export header above comes before the installed one of the same name.
vtk_module_include(SegmentedRayCast::ParaViewModule PRIVATE "${rendering}"
  "${CMAKE_CURRENT_BINARY_DIR}" ${SEGRC_INSTALLED_HEADER_DIRS})
vtk_module_link(SegmentedRayCast::ParaViewModule PUBLIC SegmentedRayCast::Core
  PRIVATE SegmentedRayCast::Logic)
