# hpe train end to end on a tiny set the test renders itself: patterns from
# the engine's pipeline, a tiny network per angle, the int8 blob, which
# `hpe blob info` must accept; the same command again (now from the pattern
# cache) must give the same blob bytes, and so must a run without the cache.
#   cmake -DHPE=path/to/hpe -DDIR=out/dir -P train_rendered_set.cmake
foreach(v HPE DIR)
  if(NOT DEFINED ${v})
    message(FATAL_ERROR "train_rendered_set.cmake: -D${v}=... is required")
  endif()
endforeach()
file(REMOVE_RECURSE ${DIR})
execute_process(COMMAND ${HPE} synth -o ${DIR}/set --frames 10 --persons 3 --size 320x240 --lighting both --seed 2031
                        --quiet RESULT_VARIABLE rc ERROR_VARIABLE err)
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "hpe synth failed (${rc}): ${err}")
endif()
# The same command three times (the provenance holds the command line, so the
# output name stays the same): extracting, from the cache, extracting again
# after the cache is removed.
set(train_args train ${DIR}/set --hidden 6 --epochs 15 --seed 4 --quiet -o ${DIR}/m.blob --curve ${DIR}/curve.png)
foreach(run a b c)
  if(run STREQUAL "c")
    file(REMOVE_RECURSE ${DIR}/set/.hpe-train-cache)
  endif()
  execute_process(COMMAND ${CMAKE_COMMAND} -E env --unset=SOURCE_DATE_EPOCH ${HPE} ${train_args}
                  RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
  if(NOT rc EQUAL 0)
    message(FATAL_ERROR "hpe train (${run}) failed (${rc}): ${out}${err}")
  endif()
  message(STATUS "hpe train (${run}):\n${err}${out}")
  file(RENAME ${DIR}/m.blob ${DIR}/${run}.blob)
  if(run STREQUAL "b" AND NOT err MATCHES "from the cache")
    message(FATAL_ERROR "the second run did not read the pattern cache: ${err}")
  endif()
  if(run STREQUAL "c" AND err MATCHES "from the cache")
    message(FATAL_ERROR "the third run read a cache that was removed: ${err}")
  endif()
endforeach()
foreach(f b.blob c.blob)
  execute_process(COMMAND ${CMAKE_COMMAND} -E compare_files ${DIR}/a.blob ${DIR}/${f} RESULT_VARIABLE same)
  if(NOT same EQUAL 0)
    message(FATAL_ERROR "same command, same data, same seed: a.blob and ${f} differ")
  endif()
endforeach()
# SOURCE_DATE_EPOCH dates the provenance: other bytes.
execute_process(COMMAND ${CMAKE_COMMAND} -E env SOURCE_DATE_EPOCH=1700000000 ${HPE} ${train_args}
                RESULT_VARIABLE rc ERROR_VARIABLE err2)
file(READ ${DIR}/m.blob dated HEX)
string(HEX "2023-11-14 22:13:20 UTC" stamp)
if(NOT rc EQUAL 0 OR NOT dated MATCHES "${stamp}")
  message(FATAL_ERROR "SOURCE_DATE_EPOCH=1700000000: no date 2023-11-14 22:13:20 UTC in the blob (${rc}): ${err2}")
endif()
if(NOT out MATCHES "pan .*tilt .*roll ")
  message(FATAL_ERROR "no per-angle test figures in the output: ${out}")
endif()
foreach(f curve.png curve.csv)
  if(NOT EXISTS ${DIR}/${f})
    message(FATAL_ERROR "no ${f}")
  endif()
endforeach()
execute_process(COMMAND ${HPE} blob info ${DIR}/a.blob RESULT_VARIABLE rc OUTPUT_VARIABLE info ERROR_VARIABLE err)
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "hpe blob info refused the model (${rc}): ${info}${err}")
endif()
if(NOT info MATCHES "pose model: +pattern gray\\+depth \\(1536 inputs\\), networks: pan tilt roll" OR
   NOT info MATCHES "pan +network: +1536 -> 6 -> 1")
  message(FATAL_ERROR "hpe blob info does not describe the model as trained: ${info}")
endif()
message(STATUS "hpe blob info:\n${info}")

# --truth-heads (a diagnostic): `all` builds a pattern from the true head of
# every frame with a person (60 here), whatever the pipeline found; `mask` and
# `depth` mix the truth into the pipeline's heads, so they have at most as many
# as the pipeline; without ground-truth disparities the option is refused by name.
file(STRINGS ${DIR}/set/frames.csv rows REGEX ",[0-9]+,(daylight|lamp),")
list(LENGTH rows with_person)
foreach(mode all mask depth)
  execute_process(COMMAND ${HPE} train ${DIR}/set --hidden 4 --epochs 3 --seed 4 --quiet --angles pan
                          --truth-heads ${mode} -o ${DIR}/truth_${mode}.blob
                  RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
  if(NOT rc EQUAL 0 OR NOT err MATCHES "hpe train: ([0-9]+) patterns \\(gray\\+depth\\)")
    message(FATAL_ERROR "hpe train --truth-heads ${mode} failed (${rc}): ${out}${err}")
  endif()
  set(n_${mode} ${CMAKE_MATCH_1})
endforeach()
execute_process(COMMAND ${HPE} train ${DIR}/set --hidden 4 --epochs 3 --seed 4 --quiet --angles pan
                        -o ${DIR}/pipe.blob RESULT_VARIABLE rc OUTPUT_VARIABLE pipe_out ERROR_VARIABLE err)
string(REGEX MATCH "hpe train: ([0-9]+) patterns \\(gray\\+depth\\)" m "${err}")
set(n_pipe ${CMAKE_MATCH_1})
# --motion-from: the process noise from another set's motion (restless persons
# turn faster: a larger q), the networks and r as without it.
execute_process(COMMAND ${HPE} synth -o ${DIR}/restless --frames 20 --persons 2 --size 320x240 --seed 2032
                        --motion restless --no-disparity --quiet RESULT_VARIABLE rc)
execute_process(COMMAND ${HPE} train ${DIR}/set --hidden 4 --epochs 3 --seed 4 --quiet --angles pan
                        --motion-from ${DIR}/restless -o ${DIR}/motion.blob
                RESULT_VARIABLE rc OUTPUT_VARIABLE motion_out ERROR_VARIABLE err)
set(noise_re "kalman noise: pan r ([0-9.]+) deg\\^2, q ([0-9.]+) deg")
string(REGEX MATCH "${noise_re}" m "${pipe_out}")
set(r_own ${CMAKE_MATCH_1})
set(q_own ${CMAKE_MATCH_2})
string(REGEX MATCH "${noise_re}" m "${motion_out}")
if(NOT rc EQUAL 0 OR r_own STREQUAL "" OR NOT CMAKE_MATCH_1 STREQUAL r_own OR NOT CMAKE_MATCH_2 GREATER q_own)
  message(FATAL_ERROR "--motion-from: (${rc}) own r ${r_own} q ${q_own}, restless r ${CMAKE_MATCH_1} q ${CMAKE_MATCH_2}: "
                      "${motion_out}${err}")
endif()
message(STATUS "--motion-from: pan q ${q_own} (the training persons) -> ${CMAKE_MATCH_2} (restless), r ${r_own} both")
# A provenance longer than the blob holds (here a command line of 3 kB) is cut
# with a mark and keeps its date; the model is written and parses.
set(many ${DIR}/restless)
foreach(i RANGE 60)
  string(APPEND many ",${DIR}/restless")
endforeach()
execute_process(COMMAND ${CMAKE_COMMAND} -E env SOURCE_DATE_EPOCH=1700000000 ${HPE} train ${DIR}/set --hidden 4 --epochs 3
                        --seed 4 --quiet --angles pan --motion-from ${many} -o ${DIR}/long.blob
                RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
execute_process(COMMAND ${HPE} blob info ${DIR}/long.blob RESULT_VARIABLE rc2 OUTPUT_VARIABLE info ERROR_VARIABLE err2)
if(NOT rc EQUAL 0 OR NOT err MATCHES "provenance is cut" OR NOT rc2 EQUAL 0 OR
   NOT info MATCHES "\[cut to the model blob's 2048 bytes\]" OR NOT info MATCHES "date: 2023-11-14 22:13:20 UTC")
  message(FATAL_ERROR "a long provenance: train (${rc}) ${err}; blob info (${rc2}) ${info}${err2}")
endif()
# --depth-span: the pattern parameter travels in the blob.
execute_process(COMMAND ${HPE} train ${DIR}/set --hidden 4 --epochs 3 --seed 4 --quiet --angles pan --depth-span 250
                        -o ${DIR}/span.blob RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
execute_process(COMMAND ${HPE} blob info ${DIR}/span.blob RESULT_VARIABLE rc2 OUTPUT_VARIABLE info ERROR_VARIABLE err2)
if(NOT rc EQUAL 0 OR NOT rc2 EQUAL 0 OR NOT info MATCHES "depth span 250 mm")
  message(FATAL_ERROR "--depth-span 250: train (${rc}) ${err}; blob info (${rc2}) ${info}${err2}")
endif()
# --mirror-test: the plain float figure it prints is the report's; the
# mirror-averaged figures for the test and cross-evaluation persons follow.
# --stretch-augment: trains and exports.
execute_process(COMMAND ${HPE} train ${DIR}/set --hidden 4 --epochs 3 --seed 4 --quiet --angles pan --mirror-test
                        --stretch-augment 5 -o ${DIR}/mirror.blob RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
string(REGEX MATCH "\npan +[0-9]+ \\| +([0-9.]+) deg" m "\n${out}")
set(plain ${CMAKE_MATCH_1})
if(NOT rc EQUAL 0 OR plain STREQUAL "" OR NOT out MATCHES "pan   test, float: ${plain} deg, mirror-averaged [0-9.]+ deg"
   OR NOT out MATCHES "pan   cross-evaluation, float: [0-9.]+ deg, mirror-averaged [0-9.]+ deg")
  message(FATAL_ERROR "--mirror-test --stretch-augment 5 (${rc}): ${out}${err}")
endif()
if(NOT n_all EQUAL with_person OR n_mask GREATER n_pipe OR n_depth GREATER n_pipe OR n_pipe EQUAL 0)
  message(FATAL_ERROR "--truth-heads: all ${n_all} patterns (want ${with_person}), mask ${n_mask}, depth ${n_depth}, "
                      "pipeline ${n_pipe}")
endif()
message(STATUS "--truth-heads: all ${n_all} of ${with_person}, mask ${n_mask}, depth ${n_depth}, pipeline ${n_pipe}")
execute_process(COMMAND ${HPE} synth -o ${DIR}/nodisp --frames 2 --persons 1 --size 320x240 --seed 2031 --no-disparity
                        --quiet RESULT_VARIABLE rc)
execute_process(COMMAND ${HPE} train ${DIR}/nodisp --hidden 4 --epochs 3 --quiet --angles pan --allow-empty-test
                        --truth-heads all -o ${DIR}/nodisp.blob RESULT_VARIABLE rc ERROR_VARIABLE err)
if(rc EQUAL 0 OR NOT err MATCHES "no ground-truth mask or disparity \\(--truth-heads\\)")
  message(FATAL_ERROR "--truth-heads on a set without disparities: (${rc}) ${err}")
endif()
