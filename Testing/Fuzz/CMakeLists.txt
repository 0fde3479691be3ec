# libFuzzer targets, one per reader: the fuzzer's bytes are written to a file with the format's
# extension and read the way the programs read them. Built only with -DSEGRC_SANITIZE=fuzzer
# (clang). Testing/Fuzz/run runs them: .ci/test briefly; docs/Testing.md gives the long command.
set(segrc_fuzz_targets
  "image_mha:.mha:IMAGE" "image_nrrd:.nrrd:IMAGE" "image_nifti:.nii:IMAGE" "image_gipl:.gipl:IMAGE"
  "image_vtk:.vtk:IMAGE" "labels_nrrd:.nrrd:LABELS" "descriptions:.txt:DESCRIPTIONS"
  "tubes_tre:.tre:TUBES" "tubes_vtp:.vtp:TUBES" "tubes_vtk:.vtk:TUBES" "labels_seg:.seg.nrrd:LABELS"
  "tubes_markups:.mrk.json:TUBES")
foreach(entry ${segrc_fuzz_targets})
  string(REPLACE ":" ";" parts ${entry})
  list(GET parts 0 name)
  list(GET parts 1 extension)
  list(GET parts 2 kind)
  add_executable(segrc_fuzz_${name} FuzzReader.cxx)
  target_compile_definitions(segrc_fuzz_${name} PRIVATE SEGRC_FUZZ_EXTENSION="${extension}"
    SEGRC_FUZZ_${kind})
  target_link_libraries(segrc_fuzz_${name} PRIVATE segrc_logic segrc_core segrc_sanitizers
    segrc_warnings)
  target_link_options(segrc_fuzz_${name} PRIVATE -fsanitize=fuzzer)
endforeach()
