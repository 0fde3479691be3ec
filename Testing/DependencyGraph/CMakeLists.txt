# The dependency graph check itself (cmake/CheckDependencyGraph.cmake): a small project with a
# target the graph leaves out, a forbidden edge, a header reached in Testing/ and a source two
# targets compile must each fail its configure with a message that names the culprit.
add_test(NAME dependency_graph_check
  COMMAND ${CMAKE_COMMAND} -DCHECK=${PROJECT_SOURCE_DIR}/cmake/CheckDependencyGraph.cmake
    -DFIXTURE=${CMAKE_CURRENT_SOURCE_DIR}/Fixture -DWORK=${CMAKE_CURRENT_BINARY_DIR}/work
    -P ${CMAKE_CURRENT_SOURCE_DIR}/RunChecks.cmake)
