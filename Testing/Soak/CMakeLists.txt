# segrc_soak: thousands of random frames through the logic and through the mapper in a window;
# it fails on memory growth or a slowdown. CTest runs a 1,000-frame version under Xvfb; the
# docs/Testing.md gives the 10,000-frame command and figures.
add_executable(segrc_soak SoakRender.cxx)
target_link_libraries(segrc_soak PRIVATE segrc_logic segrc_rendering VTK::RenderingCore
  VTK::RenderingOpenGL2 VTK::RenderingVolumeOpenGL2 segrc_vtk_warnings segrc_sanitizers)
vtk_module_autoinit(TARGETS segrc_soak MODULES VTK::RenderingOpenGL2 VTK::RenderingVolumeOpenGL2)
if(SEGRC_XVFB)
  add_test(NAME soak COMMAND ${SEGRC_WITH_OWN_XVFB} $<TARGET_FILE:segrc_soak>
    --frames 1000 --size 192x192 --phantom 128x128x50)
  # Alone: its frame times are compared, so no other test may load the machine meanwhile.
  set_tests_properties(soak PROPERTIES LABELS "OpenGL;Soak" TIMEOUT 600 RUN_SERIAL TRUE)
endif()
