add_executable(segrc_core_tests
  TestBoundaryVoxels.cxx TestGrid.cxx TestLabelMap.cxx TestParallel.cxx TestPhantom.cxx
  TestVesselTree.cxx TestVolume.cxx TestRenderer.cxx TestPaperCases.cxx ReferenceRenderer.cxx
  ReferenceRenderer.h TestCamera.cxx TestDisplayState.cxx TestExactMip.cxx TestFirstPicture.cxx
  TestBrickSkipping.cxx TestCapCulling.cxx TestCoarseSpheres.cxx TestDepthCue.cxx TestGatedDeepRays.cxx TestMarginQa.cxx TestPieceRendering.cxx TestSampleFour.cxx TestDepthBuffers.cxx FrameCompare.h
  TestScenes.h TestFrameCompare.cxx TestMarginReuse.cxx TestPrintableText.cxx TestTint.cxx TestCoveredObjects.cxx TestMarginPixels.cxx)
target_link_libraries(segrc_core_tests PRIVATE segrc_core GTest::gtest_main segrc_warnings
  segrc_sanitizers)
# The eight-wide (AVX2) path is forced where the processor has it (otherwise a machine whose
# gathers are slow would choose four at a time and leave it untested), and the sampling,
# brick-skipping and renderer tests run once more on the SSE2 path (SEGRC_NO_AVX2).
gtest_discover_tests(segrc_core_tests DISCOVERY_TIMEOUT 60 PROPERTIES ENVIRONMENT SEGRC_AVX2=1)
add_test(NAME segrc_core_tests_sse2_path
  COMMAND segrc_core_tests "--gtest_filter=SampleFour.*:SampleEight.*:BrickSkipping.*:Renderer*.*")
set_tests_properties(segrc_core_tests_sse2_path PROPERTIES ENVIRONMENT SEGRC_NO_AVX2=1)
# The choice of path itself, with neither switch set: it must take the path that timed faster.
add_test(NAME segrc_core_tests_path_choice
  COMMAND segrc_core_tests "--gtest_filter=SampleEight.ThePathIsChosenByTimingBoth")
