# The Python package, from the build tree, with Debian's python3 (python3-vtk9): the `python3`
# first on a PATH may be another build without VTK. It runs segrc_phantom, segrc_render and
# segrc_qa from the bin folder beside the package's prefix to compare with them, and reads
# ../shared/data where it is there.
find_program(SEGRC_SYSTEM_PYTHON NAMES python3 PATHS /usr/bin NO_DEFAULT_PATH)
if(SEGRC_SYSTEM_PYTHON AND SEGRC_XVFB)
  add_test(NAME python COMMAND ${SEGRC_WITH_OWN_XVFB} ${SEGRC_SYSTEM_PYTHON}
    ${CMAKE_CURRENT_SOURCE_DIR}/test_segmentedraycast.py)
  set_tests_properties(python PROPERTIES LABELS "OpenGL;Python"
    ENVIRONMENT "PYTHONPATH=${PROJECT_BINARY_DIR}/${SEGRC_PYTHON_DESTINATION};SEGRC_SHARED_DATA=${SEGRC_SHARED_DATA_DIR}")
endif()
