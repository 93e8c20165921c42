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
