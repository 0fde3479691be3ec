# The Python package, from the build tree, with Debian's python3 (python3-vtk9): the `python3`
# first on a PATH may be another build without VTK.
find_program(SEGRC_SYSTEM_PYTHON NAMES python3 PATHS /usr/bin NO_DEFAULT_PATH)
if(SEGRC_SYSTEM_PYTHON AND XVFB_RUN)
  add_test(NAME python COMMAND ${XVFB_RUN} -a -s "-screen 0 1280x1024x24" ${SEGRC_SYSTEM_PYTHON}
    ${CMAKE_CURRENT_SOURCE_DIR}/test_segmentedraycast.py)
  set_tests_properties(python PROPERTIES RESOURCE_LOCK xvfb LABELS "OpenGL;Python"
    ENVIRONMENT "PYTHONPATH=${PROJECT_BINARY_DIR}/${SEGRC_PYTHON_DESTINATION}")
endif()
