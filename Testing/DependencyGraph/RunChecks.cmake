# cmake -DCHECK=<CheckDependencyGraph.cmake> -DFIXTURE=<Fixture folder> -DWORK=<scratch>
#   -P RunChecks.cmake
# Configures the fixture once per case, with the case's fault and graph, and asserts that the
# check passes or fails as the case says, its message naming what is wrong.
cmake_minimum_required(VERSION 3.20)
# Every case's graph: these lines, the case's own, then the rules.
set(graph_head "<!-- dependency-graph -->\n```\nfx_core:  -\nfx_app:   fx_core\n")
string(APPEND graph_head "fx_tests: fx_core\n")
set(graph_tail "settings: fx_flags\nforbidden: fx_app -> Third::*\nforbidden: * -> Testing/\n")
string(APPEND graph_tail "```\n<!-- /dependency-graph -->\n")
set(failures 0)

# check_case(<name> <CASE> <extra graph lines> PASS|FAIL <regular expression of the output>)
function(check_case name fault extra expect pattern)
  file(WRITE "${WORK}/${name}.md" "Some prose.\n\n${graph_head}${extra}${graph_tail}")
  execute_process(
    COMMAND ${CMAKE_COMMAND} -S ${FIXTURE} -B ${WORK}/build -DCHECK=${CHECK}
      -DGRAPH=${WORK}/${name}.md -DCASE=${fault}
    RESULT_VARIABLE result OUTPUT_VARIABLE out ERROR_VARIABLE err)
  set(outcome FAIL)
  if(result EQUAL 0)
    set(outcome PASS)
  endif()
  if(outcome STREQUAL expect AND "${out}${err}" MATCHES "${pattern}")
    message(STATUS "${name}: ok")
  else()
    message(STATUS
      "${name}: expected ${expect} with \"${pattern}\", got exit ${result}:\n${out}${err}")
    math(EXPR n "${failures} + 1")
    set(failures ${n} PARENT_SCOPE)
  endif()
endfunction()

file(REMOVE_RECURSE "${WORK}")
check_case(the_build_is_drawn none "" PASS
  "the dependency graph in the_build_is_drawn.md is the build's")
check_case(a_target_left_out extra_target "" FAIL "fx_extra: built but not in the graph")
check_case(a_link_not_drawn none "fx_app: -\n" FAIL
  "fx_app: the graph draws \\[\\], the build links \\[fx_core\\]")
check_case(a_forbidden_edge_passed_on third_party "" FAIL
  "fx_app: sees Third::Party, which the graph forbids \\(Third::\\*\\)")
check_case(an_include_directory_in_testing include_testing "" FAIL
  "fx_core: reaches into Testing/ \\(Testing\\)")
check_case(a_header_forced_from_testing force_include "" FAIL
  "fx_app: reaches into Testing/ \\(Testing/Shim.h\\)")
check_case(variants_drawn_by_one_line variants
  "fx_variant_common: fx_core\nfx_variant_*: fx_variant_common\n" PASS "is the build's")
check_case(a_variant_linking_more variants "fx_variant_common: fx_core\nfx_variant_*: fx_core\n"
  FAIL "fx_variant_a: the graph draws \\[fx_core\\], the build links \\[fx_variant_common\\]")
check_case(a_source_compiled_twice shared_source "" FAIL
  "core.cxx: compiled by fx_core and fx_tests, and no shared-source line allows it")
check_case(a_shared_source_allowed shared_source "shared-source: core.cxx -> fx_core fx_tests\n"
  PASS "is the build's")
check_case(a_shared_source_by_another shared_source "shared-source: core.cxx -> fx_core fx_app\n"
  FAIL "core.cxx: compiled by fx_core and fx_tests")
if(failures)
  message(FATAL_ERROR "${failures} of the dependency graph check's cases went wrong")
endif()
