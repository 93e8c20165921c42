# A command that must fail: its exit status is EXIT and its output (stdout and
# stderr together) matches MATCH. For ctest, where WILL_FAIL alone would pass
# any failure (a crash included) and PASS_REGULAR_EXPRESSION ignores the status.
#   cmake -DEXIT=1 "-DMATCH=regex" "-DCMD=prog;arg;..." [-DEMU=emulator] -P expect_failure.cmake
if(NOT DEFINED CMD OR NOT DEFINED EXIT OR NOT DEFINED MATCH)
  message(FATAL_ERROR "expect_failure.cmake needs CMD, EXIT and MATCH")
endif()
set(_cmd ${CMD})
if(EMU)
  set(_cmd ${EMU} ${CMD})
endif()
execute_process(COMMAND ${_cmd} RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
set(all "${out}${err}")
if(NOT rc STREQUAL "${EXIT}")
  message(FATAL_ERROR "exit status ${rc}, expected ${EXIT}; output:\n${all}")
endif()
if(NOT all MATCHES "${MATCH}")
  message(FATAL_ERROR "the output does not say '${MATCH}':\n${all}")
endif()
message(STATUS "exit ${rc} as expected: ${all}")
