# `hpe stereo --calib` (issue 4): a raw synthetic pair (hpe synth --distort:
# lens distortion and vertical misalignment, with the SVS .ini that undoes
# them) through a calibration blob made by `hpe calib` at test time. Needs the
# host tools (hpe synth).
if(HPE_HOST_TOOLS)
  set(_sc ${CMAKE_BINARY_DIR}/tests/stereo_cli)
  set(_sc_left ${_sc}/left/000000.pgm)
  set(_sc_right ${_sc}/right/000000.pgm)
  add_test(NAME hpe.stereo_calib_pair COMMAND hpe synth --output ${_sc} --force --persons 1 --frames 1 --size 320x240
           --lighting daylight --distort --no-noise --quiet --jobs 1)
  # The blobs: raw (remap tables), rectified input, rectified input with swapped streams; and the
  # pair rectified by `hpe calib --apply`.
  add_test(NAME hpe.stereo_calib_blob_raw COMMAND hpe calib ${_sc}/calib.ini -o ${_sc}/raw.blob)
  add_test(NAME hpe.stereo_calib_blob_rect COMMAND hpe calib ${_sc}/calib_rectified.ini -o ${_sc}/rect.blob)
  add_test(NAME hpe.stereo_calib_blob_swap COMMAND hpe calib ${_sc}/calib_rectified.ini --left-right-swap
           -o ${_sc}/swap.blob)
  add_test(NAME hpe.stereo_calib_apply COMMAND hpe calib --apply ${_sc}/raw.blob ${_sc_left} ${_sc_right}
           -o ${_sc}/applied)
  set(_sc_blob_tests hpe.stereo_calib_blob_raw hpe.stereo_calib_blob_rect hpe.stereo_calib_blob_swap)
  set_tests_properties(hpe.stereo_calib_pair PROPERTIES FIXTURES_SETUP stereo_cli_pair)
  set_tests_properties(${_sc_blob_tests} PROPERTIES FIXTURES_REQUIRED stereo_cli_pair FIXTURES_SETUP stereo_cli_blobs)
  set_tests_properties(hpe.stereo_calib_apply PROPERTIES FIXTURES_REQUIRED "stereo_cli_pair;stereo_cli_blobs"
    FIXTURES_SETUP stereo_cli_applied)

  # Disparities: rectified through the blob by `hpe stereo --calib`, of the pair `hpe calib --apply`
  # rectified, of the raw pair, of the raw pair through the rectified-input blobs.
  set(_sc_runs
    "calib_raw\;${_sc_left}\;${_sc_right}\;--calib\;${_sc}/raw.blob\;--write-rectified\;${_sc}/stereo"
    "applied\;${_sc}/applied-left.pgm\;${_sc}/applied-right.pgm"
    "uncalibrated\;${_sc_left}\;${_sc_right}"
    "calib_rect\;${_sc_left}\;${_sc_right}\;--calib\;${_sc}/rect.blob"
    "calib_swap\;${_sc_right}\;${_sc_left}\;--calib\;${_sc}/swap.blob"
    "calib_ini\;${_sc_left}\;${_sc_right}\;--calib\;${_sc}/calib.ini")
  set(_sc_run_tests "")
  foreach(run IN LISTS _sc_runs)
    list(GET run 0 name)
    list(SUBLIST run 1 -1 run_args)
    add_test(NAME hpe.stereo_run_${name} COMMAND hpe stereo ${run_args} --disparities 32 -o ${_sc}/${name}.pfm)
    set_tests_properties(hpe.stereo_run_${name} PROPERTIES FIXTURES_REQUIRED "stereo_cli_blobs;stereo_cli_applied"
      FIXTURES_SETUP stereo_cli_disp)
    list(APPEND _sc_run_tests hpe.stereo_run_${name})
  endforeach()
  set(_sc_cmp ${CMAKE_COMMAND} -E compare_files)
  # The same bytes as rectifying with `hpe calib --apply` first: the pair and the disparity.
  add_test(NAME hpe.stereo_calib_equals_apply_left COMMAND ${_sc_cmp} ${_sc}/stereo-left.pgm ${_sc}/applied-left.pgm)
  add_test(NAME hpe.stereo_calib_equals_apply_right COMMAND ${_sc_cmp} ${_sc}/stereo-right.pgm ${_sc}/applied-right.pgm)
  add_test(NAME hpe.stereo_calib_equals_apply_disparity COMMAND ${_sc_cmp} ${_sc}/calib_raw.pfm ${_sc}/applied.pfm)
  # An SVS .ini is taken as hpe calib converts it: the same disparity as through its blob.
  add_test(NAME hpe.stereo_calib_ini_equals_blob COMMAND ${_sc_cmp} ${_sc}/calib_ini.pfm ${_sc}/calib_raw.pfm)
  # The remap changes the result (the raw pair is distorted and misaligned) ...
  add_test(NAME hpe.stereo_calib_remaps COMMAND ${_sc_cmp} ${_sc}/calib_raw.pfm ${_sc}/uncalibrated.pfm)
  set_tests_properties(hpe.stereo_calib_remaps PROPERTIES WILL_FAIL TRUE)
  # ... a rectified-input blob does not, and its swap flag exchanges the streams.
  add_test(NAME hpe.stereo_calib_rectified_input_is_no_remap COMMAND ${_sc_cmp} ${_sc}/calib_rect.pfm ${_sc}/uncalibrated.pfm)
  add_test(NAME hpe.stereo_calib_swap COMMAND ${_sc_cmp} ${_sc}/calib_swap.pfm ${_sc}/uncalibrated.pfm)
  set(_sc_cmp_tests hpe.stereo_calib_equals_apply_left hpe.stereo_calib_equals_apply_right
    hpe.stereo_calib_equals_apply_disparity hpe.stereo_calib_ini_equals_blob hpe.stereo_calib_remaps hpe.stereo_calib_rectified_input_is_no_remap
    hpe.stereo_calib_swap)
  set_tests_properties(${_sc_cmp_tests} PROPERTIES FIXTURES_REQUIRED stereo_cli_disp)

  # Clear errors: not a blob; a blob for another image size; --write-rectified without --calib.
  add_test(NAME hpe.stereo_calib_rejects_garbage COMMAND hpe stereo ${_sc_left} ${_sc_right}
           --calib ${PROJECT_SOURCE_DIR}/README.md -o ${_sc}/garbage.pfm)
  set_tests_properties(hpe.stereo_calib_rejects_garbage PROPERTIES FIXTURES_REQUIRED stereo_cli_pair
    PASS_REGULAR_EXPRESSION "README.md: line 1: not an SVS calibration file")
  add_test(NAME hpe.stereo_calib_rejects_size_mismatch COMMAND hpe stereo ${_sc_left} ${_sc_right}
           --calib ${CMAKE_BINARY_DIR}/tests/calib_example.blob -o ${_sc}/mismatch.pfm)
  set_tests_properties(hpe.stereo_calib_rejects_size_mismatch PROPERTIES FIXTURES_REQUIRED "stereo_cli_pair;calib_blob"
    PASS_REGULAR_EXPRESSION "000000.pgm is 320x240 but the calibration .*calib_example.blob is for 640x480")
  add_test(NAME hpe.stereo_write_rectified_needs_calib COMMAND hpe stereo ${_sc_left} ${_sc_right}
           --write-rectified ${_sc}/x -o ${_sc}/x.pfm)
  set_tests_properties(hpe.stereo_write_rectified_needs_calib PROPERTIES FIXTURES_REQUIRED stereo_cli_pair
    PASS_REGULAR_EXPRESSION "--write-rectified needs --calib")
  set_tests_properties(hpe.stereo_calib_pair ${_sc_blob_tests} hpe.stereo_calib_apply ${_sc_run_tests} ${_sc_cmp_tests}
    hpe.stereo_calib_rejects_garbage hpe.stereo_calib_rejects_size_mismatch hpe.stereo_write_rectified_needs_calib
    PROPERTIES LABELS cli)
endif()
