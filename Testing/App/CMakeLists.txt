# The host and the module: loading, version checks, self-tests (no display), and interaction
# with real VTK events in an offscreen window (under Xvfb).
set(SEGRC_BAD_MODULE_DIR ${CMAKE_CURRENT_BINARY_DIR}/badmodules)
add_library(segrc_test_bad_module MODULE BadModule.cxx)
target_link_libraries(segrc_test_bad_module PRIVATE segrc_plugin_api)
add_library(segrc_test_not_a_module MODULE NotAModule.cxx)
set_target_properties(segrc_test_bad_module segrc_test_not_a_module PROPERTIES
  LIBRARY_OUTPUT_DIRECTORY ${SEGRC_BAD_MODULE_DIR} PREFIX "lib")

add_executable(segrc_host_tests TestHost.cxx)
target_link_libraries(segrc_host_tests PRIVATE segrc_host GTest::gtest_main segrc_sanitizers)
target_compile_definitions(segrc_host_tests PRIVATE SEGRC_MODULE_DIR="${SEGRC_MODULE_DIR}"
  SEGRC_BAD_MODULE_DIR="${SEGRC_BAD_MODULE_DIR}" SEGRC_VIEWER_PROGRAM="$<TARGET_FILE:segrc_viewer>")
add_dependencies(segrc_host_tests segrc_module segrc_viewer segrc_test_bad_module segrc_test_not_a_module)
gtest_discover_tests(segrc_host_tests DISCOVERY_TIMEOUT 60)

# The interaction test opens the module with dlopen like any host and reaches its study and
# widgets through the module's own test interface (SegmentedRayCastModuleTesting.h), which is not
# part of the plugin API; it links the libraries the module links, so the types are the same.
add_executable(segrc_interaction_tests TestInteraction.cxx TestStudy.cxx)
target_link_libraries(segrc_interaction_tests PRIVATE segrc_host SegmentedRayCast::VTK segrc_logic segrc_widgets segrc_rendering
  GTest::gtest_main VTK::RenderingCore VTK::InteractionStyle VTK::RenderingOpenGL2 VTK::RenderingVolumeOpenGL2
  VTK::RenderingFreeType segrc_sanitizers)
vtk_module_autoinit(TARGETS segrc_interaction_tests MODULES VTK::RenderingOpenGL2 VTK::RenderingVolumeOpenGL2
  VTK::RenderingFreeType VTK::InteractionStyle)
target_compile_definitions(segrc_interaction_tests PRIVATE SEGRC_MODULE_DIR="${SEGRC_MODULE_DIR}"
  SEGRC_TEST_TMP_DIR="${CMAKE_CURRENT_BINARY_DIR}/tmp")
add_dependencies(segrc_interaction_tests segrc_module)
if(SEGRC_XVFB)
  add_test(NAME interaction COMMAND ${SEGRC_WITH_OWN_XVFB} $<TARGET_FILE:segrc_interaction_tests>)
  set_tests_properties(interaction PROPERTIES LABELS OpenGL)
endif()
