# SegmentedRayCast::VTK: the study as a VTK object (vtkSegmentedRayCastStudy, loading through the
# logic) together with the mapper, built as a VTK module so that VTK's own wrapping can make them
# a Python package (segmentedraycast). The mapper's code stays in segrc_rendering; its header is
# listed here only to be wrapped.
vtk_module_scan(MODULE_FILES ${CMAKE_CURRENT_SOURCE_DIR}/Study/vtk.module
  REQUEST_MODULES SegmentedRayCast::VTK PROVIDES_MODULES segrc_vtk_modules)
set(BUILD_SHARED_LIBS ON)
vtk_module_build(MODULES ${segrc_vtk_modules} INSTALL_HEADERS OFF
  CMAKE_DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/SegmentedRayCastVTK
  LICENSE_DESTINATION ${CMAKE_INSTALL_DATADIR}/licenses/SegmentedRayCastVTK
  HIERARCHY_DESTINATION ${CMAKE_INSTALL_LIBDIR}/vtk/hierarchy/SegmentedRayCastVTK)

if(SEGRC_WITH_PYTHON)
  vtk_module_python_default_destination(SEGRC_PYTHON_DESTINATION)
  set(SEGRC_PYTHON_DESTINATION ${SEGRC_PYTHON_DESTINATION} CACHE INTERNAL "the package's folder")
  vtk_module_wrap_python(MODULES ${segrc_vtk_modules} TARGET SegmentedRayCast::VTKPython
    PYTHON_PACKAGE segmentedraycast MODULE_DESTINATION ${SEGRC_PYTHON_DESTINATION}
    CMAKE_DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/SegmentedRayCastVTK
    LIBRARY_DESTINATION ${CMAKE_INSTALL_LIBDIR} BUILD_STATIC OFF INSTALL_HEADERS OFF)
  # Installed, the extension module sits in <prefix>/lib/python3/dist-packages/segmentedraycast
  # and finds the project's libraries three folders up.
  set_target_properties(SegmentedRayCastVTKPython PROPERTIES INSTALL_RPATH "$ORIGIN/../../..")
  # The package's own __init__.py: VTK first (the wrapped classes derive from its classes).
  configure_file(__init__.py.in ${PROJECT_BINARY_DIR}/${SEGRC_PYTHON_DESTINATION}/segmentedraycast/__init__.py COPYONLY)
  install(FILES ${PROJECT_BINARY_DIR}/${SEGRC_PYTHON_DESTINATION}/segmentedraycast/__init__.py
    DESTINATION ${SEGRC_PYTHON_DESTINATION}/segmentedraycast)
endif()
