# hpe train (host only): trainer, splits, pattern cache, curve.
if(HPE_HOST_TOOLS)
  hpe_test(train_test SOURCES train_test.cpp LIBS hpe_train)
  add_test(NAME hpe.train_usage
           COMMAND ${CMAKE_COMMAND} -DHPE=$<TARGET_FILE:hpe> -DDIR=${CMAKE_BINARY_DIR}/rendered/train_usage
                   -P ${CMAKE_CURRENT_SOURCE_DIR}/train_usage.cmake)
  add_test(NAME hpe.train_rendered_set
           COMMAND ${CMAKE_COMMAND} -DHPE=$<TARGET_FILE:hpe> -DDIR=${CMAKE_BINARY_DIR}/rendered/train_2031
                   -P ${CMAKE_CURRENT_SOURCE_DIR}/train_rendered_set.cmake)
  set_tests_properties(hpe.train_usage hpe.train_rendered_set PROPERTIES LABELS cli)
endif()
