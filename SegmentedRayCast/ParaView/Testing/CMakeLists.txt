# The plugin's tests: the reader's pieces rendered over MPI on one rank and on two, each frame
# against the single-process renderer and the one-rank frame; the plugin loaded into ParaView's
# server manager. Every test runs under an X server of its own (cmake/SegrcOwnXvfb.cmake): the
# ranks of one test share it, and no test shares another's.
add_executable(segrc_pv_pieces SegmentedRayCastPiecesTest.cxx)
target_link_libraries(segrc_pv_pieces PRIVATE SegmentedRayCast::ParaViewModule
  SegmentedRayCast::Core SegmentedRayCast::Logic VTK::ParallelMPI VTK::CommonDataModel)

set(pieces_dir "${CMAKE_CURRENT_BINARY_DIR}/pieces")
set(mpirun ${SEGRC_WITH_OWN_XVFB} ${MPIEXEC_EXECUTABLE} --allow-run-as-root --oversubscribe)
add_test(NAME pieces.one_rank_matches_one_process
  COMMAND ${mpirun} -np 1 $<TARGET_FILE:segrc_pv_pieces> --phantom ${pieces_dir}/phantom --write ${pieces_dir}/one-rank)
set_tests_properties(pieces.one_rank_matches_one_process PROPERTIES FIXTURES_SETUP one_rank_frames)
add_test(NAME pieces.two_ranks_match_one_rank
  COMMAND ${mpirun} -np 2 $<TARGET_FILE:segrc_pv_pieces> --phantom ${pieces_dir}/phantom --compare ${pieces_dir}/one-rank)
add_test(NAME pieces.three_ranks_match_one_rank
  COMMAND ${mpirun} -np 3 $<TARGET_FILE:segrc_pv_pieces> --phantom ${pieces_dir}/phantom --compare ${pieces_dir}/one-rank)
set_tests_properties(pieces.two_ranks_match_one_rank pieces.three_ranks_match_one_rank PROPERTIES
  FIXTURES_REQUIRED one_rank_frames TIMEOUT 300)

add_executable(segrc_pv_plugin_load SegmentedRayCastPluginLoadTest.cxx)
target_link_libraries(segrc_pv_plugin_load PRIVATE SegmentedRayCast::Logic
  ParaView::RemotingApplication ParaView::RemotingServerManager ParaView::RemotingCore)
add_test(NAME plugin.loads_into_the_server_manager
  COMMAND ${SEGRC_WITH_OWN_XVFB} $<TARGET_FILE:segrc_pv_plugin_load> $<TARGET_FILE:SegmentedRayCast> ${pieces_dir}/phantom)
set_tests_properties(plugin.loads_into_the_server_manager PROPERTIES FIXTURES_REQUIRED one_rank_frames
  FAIL_REGULAR_EXPRESSION "FAILED")

add_executable(segrc_pv_render_view SegmentedRayCastRenderViewTest.cxx)
# The conversions' header is the one the plugin module compiled (see Plugin/Module).
target_include_directories(segrc_pv_render_view PRIVATE
  "${CMAKE_CURRENT_SOURCE_DIR}/../../Rendering" "${CMAKE_BINARY_DIR}/Plugin/Module"
  ${SEGRC_INSTALLED_HEADER_DIRS})
target_link_libraries(segrc_pv_render_view PRIVATE SegmentedRayCast::ParaViewModule
  SegmentedRayCast::Logic ParaView::RemotingApplication ParaView::RemotingServerManager
  ParaView::RemotingViews VTK::IOImage VTK::RenderingCore)
foreach(ranks 1 2 3)
  add_test(NAME render_view.${ranks}_ranks_match_one_process
    COMMAND ${mpirun} -np ${ranks} $<TARGET_FILE:segrc_pv_render_view> $<TARGET_FILE:SegmentedRayCast>
      ${pieces_dir}/phantom)
  set_tests_properties(render_view.${ranks}_ranks_match_one_process PROPERTIES
    FIXTURES_REQUIRED one_rank_frames TIMEOUT 300)
endforeach()
add_test(NAME render_view.a_rank_without_its_piece_draws_nothing
  COMMAND ${mpirun} -np 2 $<TARGET_FILE:segrc_pv_render_view> $<TARGET_FILE:SegmentedRayCast>
    ${pieces_dir}/phantom --lose-rank 1)
set_tests_properties(render_view.a_rank_without_its_piece_draws_nothing PROPERTIES
  FIXTURES_REQUIRED one_rank_frames TIMEOUT 120)

add_executable(segrc_pv_state SegmentedRayCastStateTest.cxx)
target_link_libraries(segrc_pv_state PRIVATE SegmentedRayCast::Core SegmentedRayCast::Logic
  ParaView::RemotingApplication ParaView::RemotingServerManager ParaView::RemotingViews)
add_test(NAME plugin.shows_the_study_as_segmented_ray_cast
  COMMAND ${SEGRC_WITH_OWN_XVFB} $<TARGET_FILE:segrc_pv_state> $<TARGET_FILE:SegmentedRayCast> ${pieces_dir}/phantom
    ${pieces_dir}/phantom.pvsm)
set_tests_properties(plugin.shows_the_study_as_segmented_ray_cast PROPERTIES
  FIXTURES_REQUIRED one_rank_frames FAIL_REGULAR_EXPRESSION "FAILED")

# ParaView's Python (pvpython, pvbatch): Debian's python3-paraview unpacked into the build, not
# installed (installing it removes python3-vtk9 and libvtk9-dev). The scripts put its
# dist-packages first on the module path; a test that finds no unpacked folder fails.
execute_process(COMMAND dpkg-query -W -f=\${Version} paraview
  OUTPUT_VARIABLE SEGRC_PARAVIEW_PACKAGE_VERSION RESULT_VARIABLE _result ERROR_QUIET)
if(NOT _result EQUAL 0 OR NOT SEGRC_PARAVIEW_PACKAGE_VERSION)
  message(FATAL_ERROR "dpkg-query found no installed paraview package: the pvpython and pvbatch "
    "tests need its version to download the matching python3-paraview")
endif()
set(SEGRC_PYTHON3_PARAVIEW_DEB "" CACHE FILEPATH
  "python3-paraview .deb to unpack instead of downloading it (apt-get download)")
set(paraview_python_root "${CMAKE_BINARY_DIR}/python3-paraview")
set(paraview_python "${paraview_python_root}/usr/lib/python3/dist-packages")
set(paraview_python_stamp "${CMAKE_BINARY_DIR}/python3-paraview.stamp")
add_custom_command(OUTPUT "${paraview_python_stamp}"
  COMMAND ${CMAKE_COMMAND} -DDEST=${paraview_python_root}
    -DVERSION=${SEGRC_PARAVIEW_PACKAGE_VERSION} -DDEB=${SEGRC_PYTHON3_PARAVIEW_DEB}
    -DSTAMP=${paraview_python_stamp} -P "${CMAKE_CURRENT_SOURCE_DIR}/UnpackParaViewPython.cmake"
  DEPENDS "${CMAKE_CURRENT_SOURCE_DIR}/UnpackParaViewPython.cmake"
  COMMENT "Unpacking Debian's python3-paraview ${SEGRC_PARAVIEW_PACKAGE_VERSION} (not installing it)")
add_custom_target(segrc_python3_paraview ALL DEPENDS "${paraview_python_stamp}")

# segrc_render, the installed program, renders each script's reference frame.
find_program(SEGRC_RENDER segrc_render HINTS "${SegmentedRayCast_DIR}/../../../bin" NO_DEFAULT_PATH)
if(NOT SEGRC_RENDER)
  message(FATAL_ERROR "segrc_render not found beside the installed package (${SegmentedRayCast_DIR}/../../../bin): the pvpython and pvbatch tests compare with its frames")
endif()
find_program(SEGRC_PVBATCH NAMES pvbatch3.11 pvbatch REQUIRED)
find_program(SEGRC_SYSTEM_PYTHON python3 PATHS /usr/bin NO_DEFAULT_PATH REQUIRED)
# The study file, in the folder of the phantom the pieces tests write (a study file names only
# files in its folder and below), written once that folder is there.
set(python_dir "${CMAKE_CURRENT_BINARY_DIR}/python")
set(study "${pieces_dir}/phantom/phantom.segrc")
add_test(NAME python.phantom_study_file
  COMMAND ${SEGRC_SYSTEM_PYTHON} -c "open('${study}', 'w').write('phantom .\\n')")
set_tests_properties(python.phantom_study_file PROPERTIES FIXTURES_REQUIRED one_rank_frames
  FIXTURES_SETUP phantom_study)
set(script "${CMAKE_CURRENT_SOURCE_DIR}/Python/segmented_ray_cast.py")
set(script_args --paraview-python ${paraview_python} --plugin $<TARGET_FILE:SegmentedRayCast>
  --study ${study} --segrc-render ${SEGRC_RENDER})
add_test(NAME python.pvpython_matches_segrc_render
  COMMAND ${SEGRC_WITH_OWN_XVFB} ${CMAKE_COMMAND} -E env PYTHONPATH=${paraview_python}
    ${SEGRC_SYSTEM_PYTHON} ${script} ${script_args} --out ${python_dir}/pvpython)
foreach(ranks 1 2 3)
  add_test(NAME python.pvbatch_${ranks}_ranks_match_segrc_render
    COMMAND ${mpirun} -np ${ranks} ${SEGRC_PVBATCH} --symmetric ${script} ${script_args}
      --out ${python_dir}/pvbatch-${ranks})
endforeach()
set_tests_properties(python.pvpython_matches_segrc_render python.pvbatch_1_ranks_match_segrc_render
  python.pvbatch_2_ranks_match_segrc_render python.pvbatch_3_ranks_match_segrc_render PROPERTIES
  FIXTURES_REQUIRED "one_rank_frames;phantom_study" TIMEOUT 300
  FAIL_REGULAR_EXPRESSION "FAILED|Traceback")
# The user guide's ParaView Python example, run as written (Python/run_docs_example.py).
add_test(NAME python.the_guides_example_runs_as_written
  COMMAND ${SEGRC_WITH_OWN_XVFB} ${SEGRC_SYSTEM_PYTHON}
    ${CMAKE_CURRENT_SOURCE_DIR}/Python/run_docs_example.py
    ${CMAKE_CURRENT_SOURCE_DIR}/../../../docs/UserGuide.md ${CMAKE_BINARY_DIR} ${pieces_dir}/phantom
    ${python_dir}/docs-example ${SEGRC_PVBATCH})
set_tests_properties(python.the_guides_example_runs_as_written PROPERTIES
  FIXTURES_REQUIRED one_rank_frames TIMEOUT 300 FAIL_REGULAR_EXPRESSION "FAILED|Traceback")

# The parallel frame's benchmark (docs/Benchmarks.md): run it under mpirun by hand. The test
# only keeps it working on a small case, on two ranks; it asserts no speed.
add_executable(segrc_bench_parallel BenchParallel.cxx)
target_link_libraries(segrc_bench_parallel PRIVATE SegmentedRayCast::ParaViewModule
  SegmentedRayCast::Core SegmentedRayCast::Logic VTK::ParallelMPI VTK::CommonDataModel)
add_test(NAME bench_parallel.runs_on_two_ranks
  COMMAND ${mpirun} -np 2 $<TARGET_FILE:segrc_bench_parallel> --dir ${CMAKE_CURRENT_BINARY_DIR}/bench-parallel
    --sizes 64 --viewports 96 --frames 1)
set_tests_properties(bench_parallel.runs_on_two_ranks PROPERTIES TIMEOUT 300
  PASS_REGULAR_EXPRESSION "exchange > z-buffer \\+ cast from")
