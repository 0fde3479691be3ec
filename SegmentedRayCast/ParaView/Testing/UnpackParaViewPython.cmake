# Unpacks Debian's python3-paraview (ParaView's Python modules) into a folder of the build,
# never installing it: installing it would remove python3-vtk9 and libvtk9-dev, which ship the
# same vtkmodules package. The pvpython and pvbatch tests put DEST/usr/lib/python3/dist-packages
# first on the module path.
#
#   cmake -DDEST=DIR -DVERSION=5.11.0+dfsg-1+b1 [-DDEB=FILE.deb] -DSTAMP=FILE -P UnpackParaViewPython.cmake
#
# VERSION is the installed paraview package's: the Python modules must be the same build as
# the libraries they load. DEB, when given, is used instead of downloading (an offline build).
set(_modules "${DEST}/usr/lib/python3/dist-packages/paraview/simple.py")
if(NOT DEB)
  set(_download "${DEST}-download")
  file(REMOVE_RECURSE "${_download}")
  file(MAKE_DIRECTORY "${_download}")
  execute_process(COMMAND apt-get download "python3-paraview=${VERSION}"
    WORKING_DIRECTORY "${_download}" RESULT_VARIABLE _result OUTPUT_VARIABLE _out ERROR_VARIABLE _err)
  file(GLOB DEB "${_download}/python3-paraview_*.deb")
  if(NOT _result EQUAL 0 OR NOT DEB)
    message(FATAL_ERROR "could not download Debian's python3-paraview ${VERSION} "
      "(apt-get download python3-paraview=${VERSION} in ${_download}: ${_err}). The pvpython and "
      "pvbatch tests need it unpacked in ${DEST}. Run apt-get update, or download that .deb "
      "by hand and configure with -DSEGRC_PYTHON3_PARAVIEW_DEB=FILE.deb.")
  endif()
endif()
file(REMOVE_RECURSE "${DEST}")
execute_process(COMMAND dpkg-deb -x "${DEB}" "${DEST}" RESULT_VARIABLE _result ERROR_VARIABLE _err)
if(NOT _result EQUAL 0 OR NOT EXISTS "${_modules}")
  message(FATAL_ERROR "could not unpack ${DEB} into ${DEST} (dpkg-deb -x: ${_err}); "
    "${_modules} is missing")
endif()
file(WRITE "${STAMP}" "${DEB}\n")
message(STATUS "ParaView's Python modules unpacked from ${DEB} into ${DEST}")
