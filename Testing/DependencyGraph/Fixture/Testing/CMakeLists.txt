add_executable(fx_tests test.cxx)
target_link_libraries(fx_tests PRIVATE fx_core)
