find_package(benchmark REQUIRED)
add_executable(segrc_bench_boundary BenchBoundaryVoxels.cxx)
target_link_libraries(segrc_bench_boundary PRIVATE segrc_core benchmark::benchmark segrc_warnings)

if(SEGRC_WITH_VTK AND SEGRC_WITH_ITK)
  add_executable(segrc_bench_render BenchRender.cxx BenchCommon.cxx BenchCommon.h BenchSections.h
    BenchRealData.cxx BenchWindow.cxx BenchScale.cxx BenchInteractive.cxx)
  target_link_libraries(segrc_bench_render PRIVATE segrc_core segrc_logic segrc_rendering VTK::CommonSystem VTK::FiltersSources VTK::RenderingCore
    VTK::RenderingOpenGL2 VTK::RenderingVolume VTK::RenderingVolumeOpenGL2 segrc_vtk_warnings)
  target_compile_definitions(segrc_bench_render PRIVATE SEGRC_SHARED_DATA_DIR="${SEGRC_SHARED_DATA_DIR}")
  # The fixed-point mapper crashes unless the OpenGL2 volume module's factories are initialised.
  vtk_module_autoinit(TARGETS segrc_bench_render MODULES VTK::RenderingOpenGL2 VTK::RenderingVolumeOpenGL2)
endif()

# The benchmark runs in the tests as a short smoke run (a small phantom, one frame, the main and
# window sections): it must print its summary lines. Its figures come from a full run alone on
# the machine (docs/Benchmarks.md), never from a test.
if(SEGRC_WITH_VTK AND SEGRC_WITH_ITK AND SEGRC_XVFB)
  add_test(NAME bench_render_smoke COMMAND ${SEGRC_WITH_OWN_XVFB}
    $<TARGET_FILE:segrc_bench_render> --quick --frames 1 --only main --only window)
  set_tests_properties(bench_render_smoke PROPERTIES LABELS "OpenGL;Benchmark"
    PASS_REGULAR_EXPRESSION "window_ratio_vs_vtk superficial=[0-9.]+ deep=[0-9.]+.*ratio_vs_vtk_min superficial=[0-9.]+ deep=[0-9.]+")
endif()
