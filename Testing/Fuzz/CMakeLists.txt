# libFuzzer targets, one per reader: the fuzzer's bytes are written to a file with the format's
# extension and read the way the programs read them. Built only with -DSEGRC_SANITIZE=fuzzer
# (clang). Testing/Fuzz/run runs them: .ci/test briefly; docs/Testing.md gives the long command.
# FuzzReader.cxx, the reading, is compiled once; each target adds only its own entry point,
# made from FuzzTarget.cxx.in, which names its reader and extension.
add_library(segrc_fuzz_reader STATIC FuzzReader.cxx FuzzReader.h)
target_include_directories(segrc_fuzz_reader PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(segrc_fuzz_reader PUBLIC segrc_logic segrc_core segrc_sanitizers
  PRIVATE segrc_warnings)
set(segrc_fuzz_targets
  "image_mha:.mha:Image" "image_nrrd:.nrrd:Image" "image_nifti:.nii:Image" "image_gipl:.gipl:Image"
  "image_vtk:.vtk:Image" "labels_nrrd:.nrrd:Labels" "descriptions:.txt:Descriptions"
  "tubes_tre:.tre:Tubes" "tubes_vtp:.vtp:Tubes" "tubes_vtk:.vtk:Tubes" "labels_seg:.seg.nrrd:Labels"
  "tubes_markups:.mrk.json:Tubes" "colours_ctbl:.ctbl:Descriptions" "study_segrc:.segrc:Study")
foreach(entry ${segrc_fuzz_targets})
  string(REPLACE ":" ";" parts ${entry})
  list(GET parts 0 name)
  list(GET parts 1 extension)
  list(GET parts 2 reader)
  configure_file(FuzzTarget.cxx.in ${CMAKE_CURRENT_BINARY_DIR}/segrc_fuzz_${name}.cxx @ONLY)
  add_executable(segrc_fuzz_${name} ${CMAKE_CURRENT_BINARY_DIR}/segrc_fuzz_${name}.cxx)
  target_link_libraries(segrc_fuzz_${name} PRIVATE segrc_fuzz_reader segrc_sanitizers
    segrc_warnings)
  target_link_options(segrc_fuzz_${name} PRIVATE -fsanitize=fuzzer)
endforeach()
