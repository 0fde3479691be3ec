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
