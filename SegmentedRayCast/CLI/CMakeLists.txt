# Command-line programs. They see Core, Logic and the option parser only (no VTK rendering, no
# GL).
add_library(segrc_cli_support STATIC CommandLine.cxx CommandLine.h)
target_include_directories(segrc_cli_support PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(segrc_cli_support PUBLIC segrc_options segrc_core segrc_logic PRIVATE segrc_warnings segrc_sanitizers)
target_compile_definitions(segrc_cli_support PRIVATE SEGRC_VERSION="${PROJECT_VERSION}")

foreach(program Info Phantom Qa Render)
  string(TOLOWER ${program} lower)
  add_executable(segrc_${lower} SegmentedRayCast${program}.cxx)
  target_link_libraries(segrc_${lower} PRIVATE segrc_logic segrc_cli_support segrc_warnings segrc_sanitizers)
  install(TARGETS segrc_${lower} RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
endforeach()
