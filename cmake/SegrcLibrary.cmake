# segrc_add_library(<target> NAME <Name> [INSTALL] [EXPORT <set>] SOURCES ... HEADERS ...)
# One shared library of the project: the alias SegmentedRayCast::<Name>, the file name
# libSegmentedRayCast<Name>.so, a generated <target>_export.h, and its folder on the include
# path. INSTALL also installs it with its headers into the exported package, in the export set
# SegmentedRayCastTargets (no VTK needed) or the one EXPORT names. Installed, every library's
# headers share include/segrc and consumers write #include <segrc/Grid.h>; the headers' own
# quoted includes ("Grid.h", "segrc_core_export.h") find their siblings in that folder.
function(segrc_add_library target)
  cmake_parse_arguments(ARG "INSTALL" "NAME;EXPORT" "SOURCES;HEADERS" ${ARGN})
  if(NOT ARG_EXPORT)
    set(ARG_EXPORT SegmentedRayCastTargets)
  endif()
  add_library(${target} SHARED ${ARG_SOURCES} ${ARG_HEADERS})
  add_library(SegmentedRayCast::${ARG_NAME} ALIAS ${target})
  set_target_properties(${target} PROPERTIES EXPORT_NAME ${ARG_NAME} OUTPUT_NAME SegmentedRayCast${ARG_NAME}
    VERSION ${PROJECT_VERSION} SOVERSION ${PROJECT_VERSION_MAJOR})
  generate_export_header(${target} BASE_NAME ${target})
  target_include_directories(${target} PUBLIC
    $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}>
    $<BUILD_INTERFACE:${CMAKE_CURRENT_BINARY_DIR}>
    $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
  target_link_libraries(${target} PRIVATE $<BUILD_INTERFACE:segrc_sanitizers>)
  if(ARG_INSTALL)
    install(TARGETS ${target} EXPORT ${ARG_EXPORT}
      LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR} ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
      RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
    install(FILES ${ARG_HEADERS} ${CMAKE_CURRENT_BINARY_DIR}/${target}_export.h
      DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/segrc)
  endif()
endfunction()
