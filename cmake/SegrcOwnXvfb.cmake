# Render tests need an X server (Debian's VTK draws through X; Mesa's llvmpipe renders under
# Xvfb). Each such test runs under a server of its own, started and stopped by
# segrc_with_own_xvfb, so that tests running side by side, or another program's Xvfb on the same
# machine, never share or take away a test's server.
#
#   add_test(NAME x COMMAND ${SEGRC_WITH_OWN_XVFB} program args...)   when SEGRC_XVFB is found
find_program(SEGRC_XVFB Xvfb)
set(SEGRC_WITH_OWN_XVFB "${CMAKE_CURRENT_LIST_DIR}/segrc_with_own_xvfb")
if(NOT SEGRC_XVFB)
  message(WARNING "Xvfb not found: the tests that need a display will not run")
endif()
