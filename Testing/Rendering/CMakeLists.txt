# Render tests in a real VTK window. Debian's VTK renders through X, so they run as one CTest
# test under an X server of their own (Mesa llvmpipe; cmake/SegrcOwnXvfb.cmake). They hold the
# window to the core's own frame, not to stored pictures, so they do not depend on the OpenGL
# that draws them.
add_executable(segrc_rendering_tests TestSegmentedRayCastMapper.cxx)
target_link_libraries(segrc_rendering_tests PRIVATE segrc_rendering segrc_core GTest::gtest_main
  VTK::RenderingCore VTK::RenderingOpenGL2 VTK::RenderingVolumeOpenGL2 VTK::FiltersSources VTK::ImagingCore
  VTK::RenderingImage VTK::InteractionStyle segrc_sanitizers)
vtk_module_autoinit(TARGETS segrc_rendering_tests MODULES VTK::RenderingOpenGL2 VTK::RenderingVolumeOpenGL2
  VTK::InteractionStyle)
if(SEGRC_XVFB)
  add_test(NAME rendering COMMAND ${SEGRC_WITH_OWN_XVFB} $<TARGET_FILE:segrc_rendering_tests>)
  set_tests_properties(rendering PROPERTIES LABELS OpenGL)
  # The runner itself: servers started together, and another program's server stopped while
  # they run, must not reach a test (see Testing/Rendering/TestOwnXvfb.sh).
  add_test(NAME own_xvfb_per_test COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/TestOwnXvfb.sh
    ${SEGRC_WITH_OWN_XVFB} ${SEGRC_XVFB} $<TARGET_FILE:segrc_rendering_tests>
    --gtest_filter=SegmentedRayCastMapper.DrawsTheCoreFrameInAVtkWindow)
  set_tests_properties(own_xvfb_per_test PROPERTIES LABELS OpenGL TIMEOUT 300)
endif()
target_sources(segrc_rendering_tests PRIVATE TestFrameBudget.cxx)
