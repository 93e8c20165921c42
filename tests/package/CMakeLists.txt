# The board's Debian package (toolchains/package.sh), built from this board
# build, checked, extracted and run under qemu: a cross build's test.
if(CMAKE_CROSSCOMPILING AND HPE_QEMU_PATH AND HPE_TRIPLE)
  add_test(NAME package.install_and_run
           COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/package_test.sh ${HPE_CROSS_TARGET} ${CMAKE_BINARY_DIR}
                   ${PROJECT_SOURCE_DIR} ${HPE_QEMU_PATH} /usr/${HPE_TRIPLE})
  set_tests_properties(package.install_and_run PROPERTIES LABELS package SKIP_RETURN_CODE 77 TIMEOUT 300
                       PASS_REGULAR_EXPRESSION "\nPASS\n")
endif()
