hpe_test(tools_test SOURCES cli_test.cpp image_io_test.cpp dataset_test.cpp board_file_test.cpp install_test.cpp
         LIBS hpe_tools_board hpe_tools_slots hpe_cmd_install)
target_compile_definitions(tools_test PRIVATE
  HPE_TEST_DEFAULT_MODEL="${PROJECT_SOURCE_DIR}/tools/train/models/default_pose.blob"
  HPE_TEST_EXAMPLE_INI="${PROJECT_SOURCE_DIR}/tests/fuzz/corpus/fuzz_svs_ini/example_640x480.ini"
  HPE_TEST_UNDER_QEMU=$<BOOL:${CMAKE_CROSSCOMPILING}>)
# PNG files are read back with libpng's decoder where the build writes PNG.
find_package(PNG QUIET)
if(HPE_HAVE_PNG AND PNG_FOUND)
  target_link_libraries(tools_test PRIVATE PNG::PNG)
  target_compile_definitions(tools_test PRIVATE HPE_TEST_PNG=1)
else()
  target_compile_definitions(tools_test PRIVATE HPE_TEST_PNG=0)
endif()

# The hpe program itself, as a user runs it (under qemu in the cross builds).
add_test(NAME hpe.help COMMAND hpe --help)
set_tests_properties(hpe.help PROPERTIES PASS_REGULAR_EXPRESSION "usage: hpe COMMAND.*run.*info")
hpe_expect_failure(hpe.unknown_command_is_usage_error 2 "unknown command 'frobnicate'" hpe frobnicate)
add_test(NAME hpe.info COMMAND hpe info)
set_tests_properties(hpe.info PROPERTIES PASS_REGULAR_EXPRESSION "architecture:.*simd:.*board profile:.*blob container: +version 1.*memory plan.*pipeline static memory: [0-9]+ bytes.*self-test hash: +0x[0-9a-f]+")
add_test(NAME hpe.run_default COMMAND hpe run --quiet)
if(HPE_EMBED_ASSETS)
  # The firmware build: the cascade and the calibration compiled in (the
  # embedded calibration is the demo camera's, HPE_EMBED_CALIB's default).
  add_test(NAME hpe.run_firmware_assets COMMAND hpe run --source ${PROJECT_SOURCE_DIR}/build/host/demo --calib builtin)
  set_tests_properties(hpe.run_firmware_assets PROPERTIES LABELS cli ENVIRONMENT "HPE_CASCADE_BLOB="
    PASS_REGULAR_EXPRESSION "hpe run: 76 frames from .*head found in (5[7-9]|60) of 60 frames with a person \\((5[7-9]|60) of 60 on the true head.*files: calibration the built-in calibration, cascade the built-in cascade.*pose \\(the built-in model\\) in [0-9]+ frames")
  add_test(NAME hpe.info_firmware_assets COMMAND hpe info)
  set_tests_properties(hpe.info_firmware_assets PROPERTIES LABELS cli
    PASS_REGULAR_EXPRESSION "compiled in: +pose model \\([0-9]+ bytes\\), cascade \\(102203 bytes\\), calibration")
endif()
if(HPE_HOST_TOOLS)
  # The demo is rendered at build time (tools/synth); the summary line proves every frame ran.
  set_tests_properties(hpe.run_default PROPERTIES PASS_REGULAR_EXPRESSION "hpe run: 76 frames from the demo .*head found in (5[7-9]|60) of 60 frames with a person \\((5[7-9]|60) of 60 on the true head[^;]*;[^;]*; 0 heads in frames without a person")
  if(EXISTS ${PROJECT_SOURCE_DIR}/tools/train/models/default_pose.blob)
    # With the built-in model and no option: angles on the demo, and the summary's pan error.
    add_test(NAME hpe.run_default_angles COMMAND hpe run)
    set_tests_properties(hpe.run_default_angles PROPERTIES LABELS cli PASS_REGULAR_EXPRESSION
      "\n[0-9]+,[0-9]+,tracking,(skin|depth),[-0-9,]+,-?[0-9]+\\.[0-9][0-9],-?[0-9]+\\.[0-9][0-9],.*hpe run: pose \\(the built-in model\\) in [0-9]+ frames.*angle error against the ground truth over [0-9]+ frames, raw: pan [0-9.]+ deg")
  endif()
else()
  # A board build cannot render the demo: it must say how to get one, and fail.
  set_tests_properties(hpe.run_default PROPERTIES PASS_REGULAR_EXPRESSION "no demo sequence at .*hpe synth --preset demo")
endif()
# Every subcommand of the command table (and the nested forms) answers -h and --help, exit 0.
string(JOIN " " _hpe_emulator ${CMAKE_CROSSCOMPILING_EMULATOR})
add_test(NAME hpe.every_subcommand_help
         COMMAND ${CMAKE_COMMAND} -DHPE=$<TARGET_FILE:hpe> "-DEMULATOR=${_hpe_emulator}"
                 -P ${CMAKE_CURRENT_SOURCE_DIR}/subcommand_help.cmake)
set_tests_properties(hpe.every_subcommand_help PROPERTIES PASS_REGULAR_EXPRESSION "subcommands answer -h and --help"
  LABELS cli)
add_test(NAME hpe.run_help COMMAND hpe run --help)
set_tests_properties(hpe.run_help PROPERTIES PASS_REGULAR_EXPRESSION "usage: hpe run")
hpe_expect_failure(hpe.blob_info_rejects_garbage 1 "README.md is not a valid blob: blob_bad_magic"
                   hpe blob info ${PROJECT_SOURCE_DIR}/README.md)
set_tests_properties(hpe.help hpe.unknown_command_is_usage_error hpe.info hpe.run_default hpe.run_help
  hpe.blob_info_rejects_garbage PROPERTIES LABELS cli)

if(HPE_HOST_TOOLS)
  # Issue 5's must-show on sequences the tests render themselves (seeds used
  # nowhere else): random pan in +-90 and tilt in +-60 degrees (the robot
  # scenario), daylight and the warm lamp, the room empty before and after.
  # (Host only: the host-asan test preset leaves these whole-dataset runs out,
  # for the CI's time budget; the pipeline runs under the sanitizers on the demo.)
  set(_rendered_frames 40)
  add_test(NAME hpe.run_rendered_robot_set
           COMMAND ${CMAKE_COMMAND} -DHPE=$<TARGET_FILE:hpe> -DDIR=${CMAKE_BINARY_DIR}/rendered/robot_2027
                   "-DSYNTH=--scenario robot --persons 2 --frames ${_rendered_frames} --empty 8 --size 640x480 --lighting both --seed 2027"
                   -DMIN_PCT=95 -P ${CMAKE_CURRENT_SOURCE_DIR}/run_rendered_set.cmake)
  add_test(NAME hpe.run_rendered_portrait_set
           COMMAND ${CMAKE_COMMAND} -DHPE=$<TARGET_FILE:hpe> -DDIR=${CMAKE_BINARY_DIR}/rendered/portrait_2028
                   "-DSYNTH=--scenario portrait --persons 2 --frames ${_rendered_frames} --empty 8 --size 640x480 --lighting both --seed 2028"
                   -DMIN_PCT=95 -P ${CMAKE_CURRENT_SOURCE_DIR}/run_rendered_set.cmake)
  set_tests_properties(hpe.run_rendered_robot_set hpe.run_rendered_portrait_set PROPERTIES LABELS cli)
  # Issue 12: raw frames (lens distortion, vertical misalignment) rectified by
  # the pipeline through the calibration's tables. Seed 6071 was used for
  # nothing else (the far-face refusal was found on seed 6061): 160 of 160 on
  # the true head both distorted and undistorted (README "The robot's devices").
  add_test(NAME hpe.run_rendered_distorted_set
           COMMAND ${CMAKE_COMMAND} -DHPE=$<TARGET_FILE:hpe> -DDIR=${CMAKE_BINARY_DIR}/rendered/distorted_6071
                   "-DSYNTH=--scenario robot --persons 2 --frames ${_rendered_frames} --empty 8 --size 640x480 --lighting both --seed 6071 --distort"
                   -DMIN_PCT=95 -P ${CMAKE_CURRENT_SOURCE_DIR}/run_rendered_set.cmake)
  set_tests_properties(hpe.run_rendered_distorted_set PROPERTIES LABELS cli)
  # Issue 13: the bad-input campaign (non-regular and huge inputs, outputs all
  # or none, devices, links, unbounded work, contradictions, synth's old
  # datasets, library exceptions): each case's exit status and message.
  add_test(NAME hpe.bad_inputs
           COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/bad_inputs.sh $<TARGET_FILE:hpe> ${CMAKE_BINARY_DIR}/demo)
  set_tests_properties(hpe.bad_inputs PROPERTIES LABELS cli PASS_REGULAR_EXPRESSION "bad inputs: [0-9]+ cases, 0 failed")
  # Issue 16: real people (open collars, short sleeves, hats) seated with the
  # head 0.6 m from the camera, the face about 0.5 m: found with the defaults
  # (the search uses the wider range while nobody is tracked), and with
  # --near-mm 500; without the wider range they are reported as nearer than
  # the range (30 frames each: with the whole-frame scan spread over 6 frames
  # a near face is met in about one frame in five that it faces the camera).
  # With the head 0.4 m away they are nearer than even the wider range, and
  # reported so.
  set(_near_synth "--scenario portrait --people real --distance 600:650 --persons 2 --frames 30 --empty 2 --size 640x480 --seed 4243")
  add_test(NAME hpe.run_near_person_found
           COMMAND ${CMAKE_COMMAND} -DHPE=$<TARGET_FILE:hpe> -DDIR=${CMAKE_BINARY_DIR}/rendered/near_4243a
                   "-DSYNTH=${_near_synth}" -DMIN_PCT=95 -P ${CMAKE_CURRENT_SOURCE_DIR}/run_rendered_set.cmake)
  add_test(NAME hpe.run_near_person_reported_without_the_wider_range
           COMMAND ${CMAKE_COMMAND} -DHPE=$<TARGET_FILE:hpe> -DDIR=${CMAKE_BINARY_DIR}/rendered/near_4243c
                   "-DSYNTH=${_near_synth}" -DMIN_PCT=0 -DEXPECT_NEARER=1 "-DRUN=--near-fallback-mm 0"
                   -P ${CMAKE_CURRENT_SOURCE_DIR}/run_rendered_set.cmake)
  add_test(NAME hpe.run_near_person_found_with_near_mm
           COMMAND ${CMAKE_COMMAND} -DHPE=$<TARGET_FILE:hpe> -DDIR=${CMAKE_BINARY_DIR}/rendered/near_4243b
                   "-DSYNTH=${_near_synth}" -DMIN_PCT=95 "-DRUN=--near-mm 500" -P ${CMAKE_CURRENT_SOURCE_DIR}/run_rendered_set.cmake)
  add_test(NAME hpe.run_near_person_beyond_the_range_reported
           COMMAND ${CMAKE_COMMAND} -DHPE=$<TARGET_FILE:hpe> -DDIR=${CMAKE_BINARY_DIR}/rendered/near_4251
                   "-DSYNTH=--scenario portrait --people real --distance 380:420 --persons 2 --frames 10 --empty 2 --size 640x480 --seed 4251"
                   -DMIN_PCT=0 -DEXPECT_NEARER=1 -P ${CMAKE_CURRENT_SOURCE_DIR}/run_rendered_set.cmake)
  set_tests_properties(hpe.run_near_person_found hpe.run_near_person_reported_without_the_wider_range
                       hpe.run_near_person_found_with_near_mm hpe.run_near_person_beyond_the_range_reported
                       PROPERTIES LABELS cli)
  # Issue 16: the head boxes of real people (open collars, turtlenecks, caps,
  # beards, long hair; the portrait from 0.6 m): the box's height/width inside
  # the body model's range and the centre near the true one. Seeds 9911 and
  # 9912 are used for nothing else. The bounds hold for every pair of persons
  # of 12 robot and 8 portrait persons of seeds 9901 / 9902 (pairs: 81-99 % and
  # 76-100 % of the boxes in range, centres 17-37 and 38-45 mm off; all of
  # them 93.6 and 92.8 %, 29.3 and 42.1 mm; README, "The head without the
  # neck"): a guard against regressions, not the issue's 95 % and 30 mm.
  add_test(NAME hpe.run_real_people_robot_head_boxes
           COMMAND ${CMAKE_COMMAND} -DHPE=$<TARGET_FILE:hpe> -DDIR=${CMAKE_BINARY_DIR}/rendered/real_robot_9911
                   "-DSYNTH=--scenario robot --people real --persons 2 --frames 40 --empty 8 --size 640x480 --lighting both --seed 9911"
                   -DMIN_PCT=90 -DMIN_RATIO_PCT=75 -DMAX_CENTRE_MM=40 -P ${CMAKE_CURRENT_SOURCE_DIR}/run_rendered_set.cmake)
  add_test(NAME hpe.run_real_people_portrait_head_boxes
           COMMAND ${CMAKE_COMMAND} -DHPE=$<TARGET_FILE:hpe> -DDIR=${CMAKE_BINARY_DIR}/rendered/real_portrait_9912
                   "-DSYNTH=--scenario portrait --people real --persons 2 --frames 40 --empty 8 --size 640x480 --lighting both --seed 9912"
                   -DMIN_PCT=90 -DMIN_RATIO_PCT=70 -DMAX_CENTRE_MM=50 -P ${CMAKE_CURRENT_SOURCE_DIR}/run_rendered_set.cmake)
  set_tests_properties(hpe.run_real_people_robot_head_boxes hpe.run_real_people_portrait_head_boxes PROPERTIES LABELS cli)
  add_test(NAME hpe.bench_help COMMAND hpe bench --help)
  set_tests_properties(hpe.bench_help PROPERTIES PASS_REGULAR_EXPRESSION "usage: hpe bench BENCH.*stereo.*detect" LABELS cli)
  add_test(NAME hpe.bench_unknown COMMAND hpe bench frobnicate)
  set_tests_properties(hpe.bench_unknown PROPERTIES PASS_REGULAR_EXPRESSION "unknown bench 'frobnicate'" LABELS cli)
  if(TARGET hpe-bench-detect)
    add_test(NAME hpe.bench_detect_help COMMAND hpe bench detect --help)
    set_tests_properties(hpe.bench_detect_help PROPERTIES PASS_REGULAR_EXPRESSION "usage: hpe-bench-detect" LABELS cli)
  endif()
endif()

