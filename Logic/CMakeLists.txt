# segrc_logic: file I/O, the study and the module's headless logic. ITK stays PRIVATE: no public
# header includes it, so consumers need neither it nor VTK (centrelines are read by the
# project's own PolyData parsers).
segrc_add_library(segrc_logic NAME Logic INSTALL
  SOURCES BinaryImageHeaders.cxx CenterlineIO.cxx FileChecks.cxx FileChecks.h FrameIO.cxx
    DecodingBudget.cxx DecodingBudget.h ImageFileChecks.cxx ImageFileChecks.h ImageHeaderSupport.cxx ImageHeaderSupport.h ImageIO.cxx
    InfoReport.cxx ItkSupport.cxx MarginQaReport.cxx QaHtmlReport.cxx ItkSupport.h LabelDescriptionIO.cxx LegacyPolyDataReader.cxx MarkupsCurveIO.cxx
    PolyLines.h SegmentedRayCastLogic.cxx SlicerSegmentation.cxx SlicerSegmentation.h Study.cxx StudyOptions.cxx TextImageHeaders.cxx TreFileIO.cxx
    TubeTreeIO.cxx TubeTreeIOPrivate.h VtpReader.cxx XmlElements.cxx XmlElements.h
  HEADERS FrameIO.h ImageIO.h InfoReport.h MarginQaReport.h QaHtmlReport.h LabelDescriptionIO.h SegmentedRayCastLogic.h Study.h StudyOptions.h TubeTreeIO.h)
# ITK's include directories come through its targets; UseITK.cmake's directory-wide factory
# registration is not used (ItkSupport.cxx registers the formats it needs explicitly).
target_link_libraries(segrc_logic PUBLIC segrc_core
  PRIVATE segrc_options ${ITK_LIBRARIES} ZLIB::ZLIB $<BUILD_INTERFACE:nlohmann_json::nlohmann_json>
    $<BUILD_INTERFACE:segrc_warnings>)
target_include_directories(segrc_logic SYSTEM PRIVATE ${ITK_INCLUDE_DIRS})
if(CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
  # Debian's ITK headers accept only GCC; see the shim for why clang is safe (fuzzer build).
  target_compile_options(segrc_logic PRIVATE -include ${CMAKE_CURRENT_SOURCE_DIR}/ItkClangShim.h)
endif()
