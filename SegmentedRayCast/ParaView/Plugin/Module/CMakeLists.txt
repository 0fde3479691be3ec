# The reader is wrapped for ParaView's server manager; the pieces' helpers use the core's types,
# which the wrappers cannot parse, so they are left out of the wrapping.
vtk_module_add_module(SegmentedRayCast::ParaViewReaders
  CLASSES vtkSegmentedRayCastStudyReader
  SOURCES vtkSegmentedRayCastPieces.cxx
  NOWRAP_HEADERS vtkSegmentedRayCastPieces.h)
vtk_module_link(SegmentedRayCast::ParaViewReaders PUBLIC SegmentedRayCast::Core
  PRIVATE SegmentedRayCast::Logic)
