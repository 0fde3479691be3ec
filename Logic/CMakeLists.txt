# segrc_logic: file I/O, the study and the module's headless logic. ITK (and VTK for .vtp
# centrelines) stay PRIVATE: no public header includes them, so consumers need neither.
if(SEGRC_WITH_VTK)
  set(centrelines CenterlineIO.cxx)
else()
  set(centrelines CenterlineIONoVTK.cxx)
endif()
segrc_add_library(segrc_logic NAME Logic INSTALL
  SOURCES FrameIO.cxx ImageIO.cxx InfoReport.cxx ItkSupport.cxx ItkSupport.h LabelDescriptionIO.cxx
    SegmentedRayCastLogic.cxx Study.cxx TreFileIO.cxx TubeTreeIO.cxx TubeTreeIOPrivate.h ${centrelines}
  HEADERS FrameIO.h ImageIO.h InfoReport.h LabelDescriptionIO.h SegmentedRayCastLogic.h Study.h TubeTreeIO.h)
# ITK's include directories come through its targets; UseITK.cmake's directory-wide factory
# registration is not used (ItkSupport.cxx registers the formats it needs explicitly).
target_link_libraries(segrc_logic PUBLIC segrc_core
  PRIVATE ${ITK_LIBRARIES} ZLIB::ZLIB $<BUILD_INTERFACE:segrc_warnings>)
target_include_directories(segrc_logic SYSTEM PRIVATE ${ITK_INCLUDE_DIRS})
if(SEGRC_WITH_VTK)
  target_link_libraries(segrc_logic PRIVATE VTK::CommonCore VTK::CommonDataModel VTK::IOXML VTK::IOLegacy)
endif()
