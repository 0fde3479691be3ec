# Render tests in a real VTK window. Debian's VTK renders through X, so they run under xvfb-run
# (Mesa llvmpipe) as one CTest test, one X server at a time. They hold the window to the core's
# own frame, not to stored pictures, so they do not depend on the OpenGL that draws them.
find_program(XVFB_RUN xvfb-run)
add_executable(segrc_rendering_tests TestSegmentedRayCastMapper.cxx)
target_link_libraries(segrc_rendering_tests PRIVATE segrc_rendering segrc_core GTest::gtest_main
  VTK::RenderingCore VTK::RenderingOpenGL2 VTK::RenderingVolumeOpenGL2 VTK::FiltersSources VTK::ImagingCore
  VTK::RenderingImage VTK::InteractionStyle segrc_sanitizers)
vtk_module_autoinit(TARGETS segrc_rendering_tests MODULES VTK::RenderingOpenGL2 VTK::RenderingVolumeOpenGL2
  VTK::InteractionStyle)
if(XVFB_RUN)
  add_test(NAME rendering COMMAND ${XVFB_RUN} -a -s "-screen 0 1280x1024x24" $<TARGET_FILE:segrc_rendering_tests>)
  set_tests_properties(rendering PROPERTIES RESOURCE_LOCK xvfb LABELS OpenGL)
else()
  message(WARNING "xvfb-run not found: the render tests will not run")
endif()
target_sources(segrc_rendering_tests PRIVATE TestFrameBudget.cxx)
