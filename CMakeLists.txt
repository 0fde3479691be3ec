cmake_minimum_required(VERSION 3.20)

# VTK 9.1 as Debian ships it drags in MPI::MPI_C, so C must be enabled alongside C++.
project(SegmentedRayCast VERSION 0.1.0 LANGUAGES C CXX
  DESCRIPTION "Ray casting through segmented image objects (Bullitt & Aylward, IEEE TMI 2002)")

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_POSITION_INDEPENDENT_CODE ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

option(SEGRC_WITH_ITK "Build the ITK file I/O (Logic) and the programs that use it" ON)
option(SEGRC_WITH_VTK "Read VTK PolyData centrelines (and, later, render through VTK)" ON)
option(SEGRC_WITH_PYTHON "Wrap the VTK classes for Python (VTK's vtkWrapPython; needs python3-vtk9)" ON)
option(SEGRC_BUILD_TESTING "Build the GoogleTest suite" ON)
option(SEGRC_BUILD_BENCHMARKS "Build the Google Benchmark programs" ON)
# OFF; ON (AddressSanitizer + UndefinedBehaviorSanitizer); thread (ThreadSanitizer); fuzzer
# (clang only: libFuzzer coverage + ASan + UBSan, and the fuzz targets in Testing/Fuzz).
set(SEGRC_SANITIZE OFF CACHE STRING "Sanitizers: OFF, ON (address+undefined), thread or fuzzer")
set(SEGRC_SHARED_DATA_DIR "${PROJECT_SOURCE_DIR}/../shared/data" CACHE PATH
  "Optional real data sets used by tests that skip when it is absent")

include(GNUInstallDirs)
include(GenerateExportHeader)
include(cmake/SegrcLibrary.cmake)
include(cmake/SegrcOwnXvfb.cmake)
set(CMAKE_RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/bin)
set(CMAKE_LIBRARY_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/lib)
set(CMAKE_ARCHIVE_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/lib)
set(CMAKE_INSTALL_RPATH "$ORIGIN/../${CMAKE_INSTALL_LIBDIR}")

find_package(Threads REQUIRED)
find_package(glm REQUIRED)
if(NOT TARGET glm::glm AND TARGET glm)
  add_library(glm::glm ALIAS glm)
endif()

# Warnings and sanitizers travel as INTERFACE targets so that every target opts in the same way.
add_library(segrc_warnings INTERFACE)
target_compile_options(segrc_warnings INTERFACE -Wall -Wextra -Wpedantic -Wshadow -Wconversion
  -Wno-sign-conversion)
# The same for code built on VTK's class macros, whose trailing semicolons -Wpedantic reports.
add_library(segrc_vtk_warnings INTERFACE)
target_compile_options(segrc_vtk_warnings INTERFACE -Wall -Wextra -Wshadow -Wconversion -Wno-sign-conversion)
add_library(segrc_sanitizers INTERFACE)
if(SEGRC_SANITIZE STREQUAL "thread")
  target_compile_options(segrc_sanitizers INTERFACE -fsanitize=thread -fno-omit-frame-pointer)
  target_link_options(segrc_sanitizers INTERFACE -fsanitize=thread)
elseif(SEGRC_SANITIZE STREQUAL "fuzzer")
  target_compile_options(segrc_sanitizers INTERFACE -fsanitize=fuzzer-no-link,address,undefined
    -fno-omit-frame-pointer -fno-sanitize-recover=undefined)
  target_link_options(segrc_sanitizers INTERFACE -fsanitize=address,undefined)
elseif(SEGRC_SANITIZE)
  target_compile_options(segrc_sanitizers INTERFACE -fsanitize=address,undefined
    -fno-omit-frame-pointer -fno-sanitize-recover=undefined)
  target_link_options(segrc_sanitizers INTERFACE -fsanitize=address,undefined)
endif()

if(SEGRC_WITH_VTK)
  # All components in one call at the top: VTK's imported targets and the X11/GLEW targets they
  # need must live in the same directory scope.
  find_package(VTK 9.1 REQUIRED COMPONENTS CommonCore CommonDataModel CommonSystem IOXML IOLegacy IOImage
    FiltersSources FiltersCore ImagingCore RenderingCore RenderingOpenGL2 RenderingVolume RenderingVolumeOpenGL2
    RenderingImage RenderingAnnotation RenderingFreeType InteractionStyle InteractionWidgets
    OPTIONAL_COMPONENTS WrappingPythonCore)
  if(SEGRC_WITH_PYTHON AND NOT TARGET VTK::WrappingPythonCore)
    message(FATAL_ERROR "SEGRC_WITH_PYTHON needs VTK's Python wrapping (Debian: python3-vtk9 "
      "and python3-dev); or configure with -DSEGRC_WITH_PYTHON=OFF")
  endif()
endif()
if(SEGRC_WITH_ITK)
  find_package(ITK 5.2 REQUIRED COMPONENTS ITKCommon ITKIOImageBase ITKIOMeta ITKIONRRD ITKIONIFTI
    ITKIOGIPL ITKIOVTK ITKIOGDCM ITKIOPNG ITKImageGrid ITKMetaIO)
  find_package(ZLIB REQUIRED) # to check that a .nii.gz is complete (see Logic/ItkSupport.cxx)
  find_package(nlohmann_json 3 REQUIRED) # Slicer Markups (.mrk.json)
endif()

add_subdirectory(SegmentedRayCast/Core)
add_subdirectory(SegmentedRayCast/Options)
if(SEGRC_WITH_VTK)
  add_subdirectory(SegmentedRayCast/Rendering)
endif()
if(SEGRC_WITH_ITK)
  add_subdirectory(Logic)
  add_subdirectory(SegmentedRayCast/CLI)
endif()
if(SEGRC_WITH_VTK)
  add_subdirectory(Widgets)
endif()
if(SEGRC_WITH_VTK AND SEGRC_WITH_ITK)
  add_subdirectory(SegmentedRayCast/VTK)
  add_subdirectory(SegmentedRayCast/Module)
  add_subdirectory(SegmentedRayCast/App)
endif()

if(SEGRC_BUILD_TESTING)
  enable_testing()
  find_package(GTest REQUIRED)
  add_subdirectory(Testing)
endif()
if(SEGRC_SANITIZE STREQUAL "fuzzer" AND SEGRC_WITH_ITK)
  add_subdirectory(Testing/Fuzz)
endif()

# Install/export so that another project can find_package(SegmentedRayCast) and link Core and
# Logic, and with COMPONENTS Rendering the mapper (SegmentedRayCast::Rendering) and ::Widgets.
include(CMakePackageConfigHelpers)
set(SEGRC_CMAKE_DIR ${CMAKE_INSTALL_LIBDIR}/cmake/SegmentedRayCast)
install(EXPORT SegmentedRayCastTargets NAMESPACE SegmentedRayCast:: DESTINATION ${SEGRC_CMAKE_DIR})
if(SEGRC_WITH_VTK)
  install(EXPORT SegmentedRayCastVTKTargets NAMESPACE SegmentedRayCast:: DESTINATION ${SEGRC_CMAKE_DIR})
endif()
configure_package_config_file(cmake/SegmentedRayCastConfig.cmake.in
  ${PROJECT_BINARY_DIR}/SegmentedRayCastConfig.cmake INSTALL_DESTINATION ${SEGRC_CMAKE_DIR})
write_basic_package_version_file(${PROJECT_BINARY_DIR}/SegmentedRayCastConfigVersion.cmake
  COMPATIBILITY SameMinorVersion)
install(FILES ${PROJECT_BINARY_DIR}/SegmentedRayCastConfig.cmake
  ${PROJECT_BINARY_DIR}/SegmentedRayCastConfigVersion.cmake DESTINATION ${SEGRC_CMAKE_DIR})

# The dependency graph in docs/Design.md is the build's: every target, the forbidden edges, the
# shared sources (see cmake/CheckDependencyGraph.cmake).
include(cmake/CheckDependencyGraph.cmake)
segrc_check_dependency_graph(${PROJECT_SOURCE_DIR}/docs/Design.md)
