# What the widgets compute without a window: plain functions, run with no display (no Xvfb, no
# OpenGL label), so they are tested wherever the library builds.
add_executable(segrc_widgets_tests TestLegibleColor.cxx)
target_link_libraries(segrc_widgets_tests PRIVATE segrc_widgets GTest::gtest_main segrc_sanitizers)
gtest_discover_tests(segrc_widgets_tests DISCOVERY_TIMEOUT 60)
