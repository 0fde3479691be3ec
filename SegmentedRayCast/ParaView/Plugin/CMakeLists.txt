paraview_add_plugin(SegmentedRayCast
  REQUIRED_ON_SERVER
  VERSION "0.1"
  XML_DOCUMENTATION OFF
  MODULES SegmentedRayCast::ParaViewModule
  MODULE_FILES "${CMAKE_CURRENT_SOURCE_DIR}/Module/vtk.module"
  SERVER_MANAGER_XML SegmentedRayCast.xml)
