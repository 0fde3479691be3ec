find_package(benchmark REQUIRED)
add_executable(segrc_bench_boundary BenchBoundaryVoxels.cxx)
target_link_libraries(segrc_bench_boundary PRIVATE segrc_core benchmark::benchmark segrc_warnings)

if(SEGRC_WITH_VTK AND SEGRC_WITH_ITK)
  add_executable(segrc_bench_render BenchRender.cxx BenchCommon.cxx BenchCommon.h BenchSections.h
    BenchRealData.cxx BenchWindow.cxx BenchScale.cxx)
  target_link_libraries(segrc_bench_render PRIVATE segrc_core segrc_logic segrc_rendering VTK::CommonSystem VTK::FiltersSources VTK::RenderingCore
    VTK::RenderingOpenGL2 VTK::RenderingVolume VTK::RenderingVolumeOpenGL2 segrc_vtk_warnings)
  target_compile_definitions(segrc_bench_render PRIVATE SEGRC_SHARED_DATA_DIR="${SEGRC_SHARED_DATA_DIR}")
  # The fixed-point mapper crashes unless the OpenGL2 volume module's factories are initialised.
  vtk_module_autoinit(TARGETS segrc_bench_render MODULES VTK::RenderingOpenGL2 VTK::RenderingVolumeOpenGL2)
endif()
