# hpe eval (host only): the quick evaluation end to end, its report's structure and bounds,
# the same figures from a second run with the same seed, and a resumed run that redoes nothing.
if(HPE_HOST_TOOLS)
  add_test(NAME hpe.eval_quick
           COMMAND ${CMAKE_COMMAND} -DHPE=$<TARGET_FILE:hpe> -DDIR=${CMAKE_BINARY_DIR}/rendered/eval_quick
                   -P ${CMAKE_CURRENT_SOURCE_DIR}/eval_quick.cmake)
  set_tests_properties(hpe.eval_quick PROPERTIES LABELS cli TIMEOUT 900)
endif()
