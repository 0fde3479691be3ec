# The ParaView plugin: its own project, built against ParaView's VTK (Debian's paraview-dev),
# never in one project with the system VTK the rest of SegmentedRayCast uses. It links only the
# VTK-free parts of the installed package: the core and the logic (file I/O; ITK stays inside
# the logic's shared library).
#
#   cmake --install build --prefix build/install
#   cmake -S SegmentedRayCast/ParaView -B build-paraview -DCMAKE_PREFIX_PATH=$PWD/build/install
cmake_minimum_required(VERSION 3.13)
project(SegmentedRayCastParaView C CXX)
set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)

# Debian's paraview-dev describes ParaView's Python modules as imported targets, but their files
# come with python3-paraview, which cannot be installed beside python3-vtk9 (both ship the
# vtkmodules package; installing it removes libvtk9-dev). CMake's check that every imported
# file exists then stops the configuration. Nothing here links a Python target, so while ParaView
# is found that check's complaint about a missing file under dist-packages is counted, not fatal.
set(_segrc_missing_python_files 0)
function(message mode)
  set(_text "${ARGN}")
  if(mode STREQUAL "FATAL_ERROR" AND _segrc_finding_paraview AND _text MATCHES "references the file" AND (_text MATCHES "dist-packages" OR _text MATCHES "/usr/bin/pv(python|batch)"))
    math(EXPR _n "${_segrc_missing_python_files} + 1")
    set(_segrc_missing_python_files ${_n} PARENT_SCOPE)
    return()
  endif()
  _message(${mode} ${ARGN})
endfunction()
set(_segrc_finding_paraview ON)
find_package(ParaView 5.11 REQUIRED COMPONENTS RemotingCore RemotingServerManager RemotingApplication
  RemotingViews VTKExtensionsCore)
# ParaView's own VTK, with the modules (and their find-packages: X11, GLEW) that rendering needs.
find_package(VTK REQUIRED COMPONENTS RenderingOpenGL2 RenderingUI RenderingVolume ParallelMPI IOImage
  PATHS "${ParaView_DIR}/vtk" NO_DEFAULT_PATH)
set(_segrc_finding_paraview OFF)
message(STATUS "ParaView ${ParaView_VERSION}: ${_segrc_missing_python_files} of its Python targets' files are absent (python3-paraview is not installed, and nothing here needs it)")
find_package(SegmentedRayCast REQUIRED)
# The project's mapper sources, compiled here a second time (Plugin/Module), were written beside
# the core's headers and include them as "Camera.h"; the installed headers' own folder
# (include/segrc, where this project's sources find them as <segrc/Camera.h>) stands in for that.
get_target_property(_segrc_include SegmentedRayCast::Core INTERFACE_INCLUDE_DIRECTORIES)
list(TRANSFORM _segrc_include APPEND "/segrc" OUTPUT_VARIABLE SEGRC_INSTALLED_HEADER_DIRS)
find_package(MPI REQUIRED COMPONENTS C)

# Debian ships neither ParaView's wrapping hierarchy files (what the client-server wrapper reads
# to know each class's superclasses) nor a package that has them. Where the system VTK 9.1 has
# the same module's file (the VTK modules: the same classes and headers), it stands in. For the
# ParaView module whose classes the plugin derives from (RemotingViews: the representation's
# superclass), the file is made here once, from its headers, by ParaView's own
# vtkWrapHierarchy; the other ParaView modules get an empty one.
set(_segrc_system_hierarchy "/usr/lib/${CMAKE_LIBRARY_ARCHITECTURE}/vtk/hierarchy/VTK")
file(GLOB _segrc_vtk_hierarchies "${_segrc_system_hierarchy}/*-hierarchy.txt")
get_property(_segrc_imported DIRECTORY PROPERTY IMPORTED_TARGETS)
foreach(_target IN LISTS _segrc_imported)
  get_property(_hierarchy TARGET ${_target} PROPERTY INTERFACE_vtk_module_hierarchy)
  if(NOT _hierarchy OR EXISTS "${_hierarchy}")
    continue()
  endif()
  get_filename_component(_name "${_hierarchy}" NAME)
  set(_made "${CMAKE_BINARY_DIR}/hierarchy/${_name}")
  if(EXISTS "${_segrc_system_hierarchy}/${_name}")
    set(_made "${_segrc_system_hierarchy}/${_name}")
  elseif(_target STREQUAL "ParaView::RemotingViews" AND NOT EXISTS "${_made}")
    get_property(_headers TARGET ${_target} PROPERTY INTERFACE_vtk_module_headers)
    get_property(_library TARGET ${_target} PROPERTY INTERFACE_vtk_module_library_name)
    set(_data "")
    foreach(_header IN LISTS _headers)
      string(APPEND _data "${_header};${_library}\n")
    endforeach()
    file(WRITE "${CMAKE_BINARY_DIR}/hierarchy/${_library}.data" "${_data}")
    list(JOIN _segrc_vtk_hierarchies "\"\n\"" _depends)
    file(WRITE "${CMAKE_BINARY_DIR}/hierarchy/${_library}.depends" "\"${_depends}\"\n")
    execute_process(
      COMMAND vtkWrapHierarchy-pv5.11 -I/usr/include/paraview-5.11 -o "${_made}"
        "${CMAKE_BINARY_DIR}/hierarchy/${_library}.data"
        "@${CMAKE_BINARY_DIR}/hierarchy/${_library}.depends"
      RESULT_VARIABLE _result ERROR_VARIABLE _error)
    if(NOT _result EQUAL 0)
      message(FATAL_ERROR "could not make ${_name} from ParaView's headers: ${_error}")
    endif()
  elseif(NOT EXISTS "${_made}")
    file(WRITE "${_made}" "")
  endif()
  set_property(TARGET ${_target} PROPERTY INTERFACE_vtk_module_hierarchy "${_made}")
endforeach()

option(BUILD_SHARED_LIBS "Build shared libraries" ON)
include(GNUInstallDirs)
# Its tests that draw run under X servers of their own, as the main project's do.
include("${CMAKE_CURRENT_SOURCE_DIR}/../../cmake/SegrcOwnXvfb.cmake")
set(CMAKE_RUNTIME_OUTPUT_DIRECTORY "${CMAKE_BINARY_DIR}/bin")
set(CMAKE_LIBRARY_OUTPUT_DIRECTORY "${CMAKE_BINARY_DIR}/lib")
set(CMAKE_ARCHIVE_OUTPUT_DIRECTORY "${CMAKE_BINARY_DIR}/lib")

paraview_plugin_scan(
  PLUGIN_FILES "${CMAKE_CURRENT_SOURCE_DIR}/Plugin/paraview.plugin"
  PROVIDES_PLUGINS plugins
  ENABLE_BY_DEFAULT ON)
paraview_plugin_build(
  RUNTIME_DESTINATION "${CMAKE_INSTALL_BINDIR}"
  LIBRARY_DESTINATION "${CMAKE_INSTALL_LIBDIR}"
  LIBRARY_SUBDIRECTORY "paraview-plugins"
  PLUGINS_FILE_NAME "segmentedraycast.plugins.xml"
  PLUGINS ${plugins})

enable_testing()
add_subdirectory(Testing)

# The same dependency graph as the main project's (see cmake/CheckDependencyGraph.cmake), over
# this project's targets.
include("${CMAKE_CURRENT_SOURCE_DIR}/../../cmake/CheckDependencyGraph.cmake")
segrc_check_dependency_graph("${CMAKE_CURRENT_SOURCE_DIR}/../../docs/Design.md"
  ROOT "${CMAKE_CURRENT_SOURCE_DIR}/../..")
