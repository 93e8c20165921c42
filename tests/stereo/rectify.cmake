# Rectification, calibration blob, SVS .ini parser and `hpe calib` (issue 4).
set(_calib_test_libs hpe_stereo_rectify hpe_tools_calib hpe_cmd_calib)
set(_calib_test_defs "")
if(NOT CMAKE_CROSSCOMPILING)
  find_package(OpenCV QUIET COMPONENTS core calib3d)
endif()
hpe_test(calib_test SOURCES rectify_test.cpp svs_ini_test.cpp LIBS ${_calib_test_libs})
if(OpenCV_FOUND)
  target_link_libraries(calib_test PRIVATE opencv_core opencv_calib3d)
  target_include_directories(calib_test SYSTEM PRIVATE ${OpenCV_INCLUDE_DIRS})
  target_compile_definitions(calib_test PRIVATE HPE_HAVE_OPENCV=1)
endif()

# The hpe program itself.
add_test(NAME hpe.calib_help COMMAND hpe calib --help)
set_tests_properties(hpe.calib_help PROPERTIES PASS_REGULAR_EXPRESSION "usage: hpe calib")
add_test(NAME hpe.calib_write_example COMMAND hpe calib --write-example ${CMAKE_BINARY_DIR}/tests/calib_example.ini)
add_test(NAME hpe.calib_example COMMAND hpe calib ${CMAKE_BINARY_DIR}/tests/calib_example.ini
         -o ${CMAKE_BINARY_DIR}/tests/calib_example.blob)
add_test(NAME hpe.calib_check COMMAND hpe calib --check ${CMAKE_BINARY_DIR}/tests/calib_example.blob)
set_tests_properties(hpe.calib_write_example PROPERTIES FIXTURES_SETUP calib_ini)
set_tests_properties(hpe.calib_example PROPERTIES FIXTURES_REQUIRED calib_ini FIXTURES_SETUP calib_blob)
set_tests_properties(hpe.calib_check PROPERTIES FIXTURES_REQUIRED calib_blob
  PASS_REGULAR_EXPRESSION "image: +640x480.*focal length: +515.*baseline: +89")
hpe_expect_failure(hpe.calib_rejects_garbage 1 "CMakeLists.txt: line 1: not an SVS calibration file"
                   hpe calib ${PROJECT_SOURCE_DIR}/CMakeLists.txt -o ${CMAKE_BINARY_DIR}/tests/garbage.blob)
set_tests_properties(hpe.calib_help hpe.calib_write_example hpe.calib_example hpe.calib_check
  hpe.calib_rejects_garbage PROPERTIES LABELS cli)
