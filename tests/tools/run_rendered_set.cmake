# Renders a random-pose sequence with hpe synth and runs hpe run on it; fails
# unless the head is on the true head (ground-truth mask) in at least MIN_PCT
# percent of the frames with a person and no head is reported without one.
#   cmake -DHPE=path/to/hpe -DDIR=out/dir -DSYNTH="--scenario robot ..." -DMIN_PCT=95 -P run_rendered_set.cmake
# Optional: -DRUN="--near-mm 500" (options of hpe run), -DEXPECT_NEARER=1 (the
# summary must report faces nearer than the disparity range).
foreach(v HPE DIR SYNTH MIN_PCT)
  if(NOT DEFINED ${v})
    message(FATAL_ERROR "run_rendered_set.cmake: -D${v}=... is required")
  endif()
endforeach()
separate_arguments(_synth UNIX_COMMAND "${SYNTH}")
file(REMOVE_RECURSE ${DIR})
execute_process(COMMAND ${HPE} synth -o ${DIR} ${_synth} --quiet RESULT_VARIABLE rc ERROR_VARIABLE err OUTPUT_VARIABLE out)
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "hpe synth failed (${rc}): ${err}")
endif()
separate_arguments(_run UNIX_COMMAND "${RUN}")
execute_process(COMMAND ${HPE} run --source ${DIR} --quiet ${_run} RESULT_VARIABLE rc ERROR_VARIABLE summary
                OUTPUT_VARIABLE out)
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "hpe run failed (${rc}): ${summary}")
endif()
message(STATUS "hpe synth ${SYNTH}\n${summary}")
if(EXPECT_NEARER AND NOT summary MATCHES "in [0-9]+ frames a face or head was nearer than the disparity range")
  message(FATAL_ERROR "the summary does not report the faces nearer than the disparity range")
endif()
if(summary MATCHES "head found in ([0-9]+) of ([0-9]+) frames with a person \\(([0-9]+) of [0-9]+ on the true head")
  set(_found ${CMAKE_MATCH_1})
  set(_with_person ${CMAKE_MATCH_2})
  set(_on_head ${CMAKE_MATCH_3})
elseif(summary MATCHES "head found in (0) of ([0-9]+) frames with a person;")
  set(_found 0)
  set(_with_person ${CMAKE_MATCH_2})
  set(_on_head 0)
else()
  message(FATAL_ERROR "no summary line with ground truth in the output of hpe run")
endif()
if(NOT summary MATCHES "; ([0-9]+) heads in frames without a person")
  message(FATAL_ERROR "no count of heads in frames without a person")
endif()
set(_false ${CMAKE_MATCH_1})
math(EXPR _lhs "${_on_head} * 100")
math(EXPR _rhs "${MIN_PCT} * ${_with_person}")
if(_lhs LESS _rhs OR NOT _false EQUAL 0 OR _with_person EQUAL 0)
  message(FATAL_ERROR "head on the true head in ${_on_head} of ${_with_person} frames with a person "
                      "(need ${MIN_PCT} %), ${_false} heads without a person (need 0)")
endif()
message(STATUS "rendered set: head on the true head in ${_on_head} of ${_with_person} frames with a person, "
               "${_false} heads in frames without a person: ok")
# A passing set is removed (hundreds of MB each); a failing one stays for a look. -DKEEP=1 keeps it.
if(NOT KEEP)
  file(REMOVE_RECURSE ${DIR})
endif()
