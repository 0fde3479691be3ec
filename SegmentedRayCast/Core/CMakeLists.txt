# segrc_core: the data model and the method, plain C++17 + GLM. It must never see VTK or ITK.
set(headers BoundaryVoxels.h Camera.h DepthBuffers.h Error.h Grid.h LabelMap.h Parallel.h Phantom.h Renderer.h
  Scene.h StandardViews.h TransferFunction.h TransferFunctionPresets.h VesselTree.h Volume.h)
add_library(segrc_core SHARED
  BoundaryVoxels.cxx Camera.cxx DepthBuffers.cxx Grid.cxx LabelMap.cxx Parallel.cxx Phantom.cxx RayCasting.cxx
  RayCasting.h Renderer.cxx Scene.cxx StandardViews.cxx TransferFunction.cxx TransferFunctionPresets.cxx VesselTree.cxx Volume.cxx ${headers})
add_library(SegmentedRayCast::Core ALIAS segrc_core)
set_target_properties(segrc_core PROPERTIES EXPORT_NAME Core OUTPUT_NAME SegmentedRayCastCore
  VERSION ${PROJECT_VERSION} SOVERSION ${PROJECT_VERSION_MAJOR})
generate_export_header(segrc_core BASE_NAME segrc_core)
target_include_directories(segrc_core PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}>
  $<BUILD_INTERFACE:${CMAKE_CURRENT_BINARY_DIR}>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}/SegmentedRayCast>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_link_libraries(segrc_core PUBLIC glm::glm Threads::Threads
  PRIVATE $<BUILD_INTERFACE:segrc_warnings> $<BUILD_INTERFACE:segrc_sanitizers>)

install(TARGETS segrc_core EXPORT SegmentedRayCastTargets
  LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR} ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
  RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
install(FILES ${headers} ${CMAKE_CURRENT_BINARY_DIR}/segrc_core_export.h
  DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/SegmentedRayCast)
