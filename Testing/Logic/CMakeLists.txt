# segrc_qa's HTML report is opened in headless Chromium (Debian's chromium, which .ci/setup
# installs). When it is missing the test fails and says what to do; a build that does not want
# the browser turns the option off, and the test is then skipped.
option(SEGRC_TEST_IN_CHROMIUM "Check segrc_qa's HTML report in headless Chromium" ON)
if(SEGRC_TEST_IN_CHROMIUM)
  find_program(SEGRC_CHROMIUM NAMES chromium chromium-browser)
  set(segrc_chromium_program "${SEGRC_CHROMIUM}")
else()
  set(segrc_chromium_program "")
endif()

add_executable(segrc_logic_tests
  TestCenterlineIO.cxx TestHostileFiles.cxx TestImageIO.cxx TestLabelMapIO.cxx TestMarginQaReport.cxx TestQaPictures.cxx TestQaHtmlReport.cxx TestOptionParser.cxx TestPrograms.cxx TestSharedData.cxx TestSlicerFiles.cxx TestHostileSlicerFiles.cxx
  TestTubeTreeIO.cxx TestSegmentedRayCastLogic.cxx TestStudyFile.cxx TestStudySlices.cxx TestSupport.cxx TestSupport.h)
# The tests write their own bad files with ITK (vector, 4-D, truncated) and VTK (centrelines).
target_link_libraries(segrc_logic_tests PRIVATE segrc_logic segrc_core segrc_options GTest::gtest_main ${ITK_LIBRARIES} ZLIB::ZLIB
  VTK::CommonCore VTK::CommonDataModel VTK::IOXML VTK::IOLegacy nlohmann_json::nlohmann_json segrc_sanitizers)
target_include_directories(segrc_logic_tests SYSTEM PRIVATE ${ITK_INCLUDE_DIRS})
target_compile_definitions(segrc_logic_tests PRIVATE
  SEGRC_SHARED_DATA_DIR="${SEGRC_SHARED_DATA_DIR}"
  SEGRC_TEST_TMP_DIR="${CMAKE_CURRENT_BINARY_DIR}/tmp"
  SEGRC_INFO_PROGRAM="$<TARGET_FILE:segrc_info>"
  SEGRC_PHANTOM_PROGRAM="$<TARGET_FILE:segrc_phantom>"
  SEGRC_RENDER_PROGRAM="$<TARGET_FILE:segrc_render>"
  SEGRC_QA_PROGRAM="$<TARGET_FILE:segrc_qa>"
  SEGRC_CHROMIUM_PROGRAM="${segrc_chromium_program}")
add_dependencies(segrc_logic_tests segrc_info segrc_phantom segrc_qa segrc_render)
gtest_discover_tests(segrc_logic_tests DISCOVERY_TIMEOUT 60)
