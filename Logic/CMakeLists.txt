# segrc_logic: file I/O and the study. ITK (and VTK for .vtp centrelines) stay PRIVATE: no public
# header includes them, so consumers of this shared library need neither.
set(headers FrameIO.h ImageIO.h InfoReport.h LabelDescriptionIO.h SegmentedRayCastLogic.h Study.h TubeTreeIO.h)
set(sources FrameIO.cxx ImageIO.cxx InfoReport.cxx ItkSupport.cxx LabelDescriptionIO.cxx SegmentedRayCastLogic.cxx Study.cxx TreFileIO.cxx
  TubeTreeIO.cxx)
if(SEGRC_WITH_VTK)
  list(APPEND sources CenterlineIO.cxx)
else()
  list(APPEND sources CenterlineIONoVTK.cxx)
endif()
add_library(segrc_logic SHARED ${sources} ${headers})
add_library(SegmentedRayCast::Logic ALIAS segrc_logic)
set_target_properties(segrc_logic PROPERTIES EXPORT_NAME Logic OUTPUT_NAME SegmentedRayCastLogic
  VERSION ${PROJECT_VERSION} SOVERSION ${PROJECT_VERSION_MAJOR})
generate_export_header(segrc_logic BASE_NAME segrc_logic)
target_include_directories(segrc_logic PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}>
  $<BUILD_INTERFACE:${CMAKE_CURRENT_BINARY_DIR}>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}/SegmentedRayCast>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
# ITK's include directories come through its targets; UseITK.cmake's directory-wide factory
# registration is not used (ItkSupport.cxx registers the formats it needs explicitly).
target_link_libraries(segrc_logic PUBLIC segrc_core
  PRIVATE ${ITK_LIBRARIES} ZLIB::ZLIB $<BUILD_INTERFACE:segrc_warnings> $<BUILD_INTERFACE:segrc_sanitizers>)
target_include_directories(segrc_logic SYSTEM PRIVATE ${ITK_INCLUDE_DIRS})
if(SEGRC_WITH_VTK)
  target_link_libraries(segrc_logic PRIVATE VTK::CommonCore VTK::CommonDataModel VTK::IOXML VTK::IOLegacy)
endif()

install(TARGETS segrc_logic EXPORT SegmentedRayCastTargets
  LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR} ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
  RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
install(FILES ${headers} ${CMAKE_CURRENT_BINARY_DIR}/segrc_logic_export.h
  DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/SegmentedRayCast)
