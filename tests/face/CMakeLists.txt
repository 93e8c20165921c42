hpe_test(face_skin_test SOURCES skin_blob_test.cpp pixel_kernels_test.cpp LIBS hpe_face)
hpe_test(face_depth_test SOURCES depth_head_test.cpp LIBS hpe_face)
hpe_test(face_neck_test SOURCES neck_test.cpp LIBS hpe_face)
hpe_test(face_test SOURCES
  cascade_blob_test.cpp
  cascade_xml_test.cpp
  detect_test.cpp
  integral_test.cpp
  LIBS hpe_face hpe_tools_cascade)

# Agreement with OpenCV's CascadeClassifier (host only, needs libopencv-dev).
if(HPE_HOST_TOOLS)
  find_package(OpenCV QUIET COMPONENTS core imgproc objdetect imgcodecs)
  if(OpenCV_FOUND)
    hpe_test(face_opencv_test SOURCES opencv_agreement_test.cpp LIBS hpe_face hpe_tools_cascade ${OpenCV_LIBS})
    target_include_directories(face_opencv_test SYSTEM PRIVATE ${OpenCV_INCLUDE_DIRS})
    target_compile_definitions(face_opencv_test PRIVATE HPE_BIN="$<TARGET_FILE:hpe>")
  endif()
endif()

# The two commands as a user runs them (under qemu in the cross builds).
set(_cv_cascades /usr/share/opencv4/haarcascades)
if(HPE_HAVE_PUGIXML AND EXISTS ${_cv_cascades}/haarcascade_frontalface_default.xml)
  add_test(NAME hpe.cascade_default COMMAND hpe cascade ${_cv_cascades}/haarcascade_frontalface_default.xml
           -o ${CMAKE_BINARY_DIR}/face/frontalface_default.blob --cpp ${CMAKE_BINARY_DIR}/face/frontalface_default.cpp)
  set_tests_properties(hpe.cascade_default PROPERTIES PASS_REGULAR_EXPRESSION "24x24 window, 25 stages, 2913 trees")
  add_test(NAME hpe.cascade_alt2 COMMAND hpe cascade ${_cv_cascades}/haarcascade_frontalface_alt2.xml
           -o ${CMAKE_BINARY_DIR}/face/frontalface_alt2.blob)
  set_tests_properties(hpe.cascade_alt2 PROPERTIES PASS_REGULAR_EXPRESSION "20x20 window, 20 stages, 1047 trees")
  hpe_expect_failure(hpe.cascade_refuses_tilted 1 "feature 0 uses tilted \\(45 degree\\) rectangles"
                     hpe cascade ${_cv_cascades}/haarcascade_eye_tree_eyeglasses.xml -o ${CMAKE_BINARY_DIR}/face/refused.blob)
  set_tests_properties(hpe.cascade_default hpe.cascade_alt2 PROPERTIES LABELS cli)
endif()
if(HPE_HAVE_PUGIXML)
  hpe_expect_failure(hpe.cascade_refuses_garbage 1 "README.md: XML: line [0-9]+"
                     hpe cascade ${PROJECT_SOURCE_DIR}/README.md -o ${CMAKE_BINARY_DIR}/face/x.blob)
  add_test(NAME hpe.cascade_refuses_malformed_xml COMMAND hpe cascade ${PROJECT_SOURCE_DIR}/tests/face/malformed_cascade.xml
           -o ${CMAKE_BINARY_DIR}/face/x.blob)
  set_tests_properties(hpe.cascade_refuses_malformed_xml PROPERTIES LABELS cli
    PASS_REGULAR_EXPRESSION "malformed_cascade.xml: XML: line 7: Start-end tags mismatch")
endif()
add_test(NAME hpe.detect_help COMMAND hpe detect --help)
set_tests_properties(hpe.detect_help PROPERTIES PASS_REGULAR_EXPRESSION "usage: hpe detect")
set_tests_properties(hpe.detect_help PROPERTIES LABELS cli)
file(MAKE_DIRECTORY ${CMAKE_BINARY_DIR}/face)

# hpe detect --skin on a frame of the demo (rendered at build time on the host):
# the frontal face at 2.3 m passes the depth check and its head is found there,
# cut at the neck: the rendered head mask's box is 302,174,37x46 (crown to
# chin), the head box must be within a few pixels of it.
if(HPE_HOST_TOOLS AND EXISTS ${_cv_cascades}/haarcascade_frontalface_default.xml)
  set(_demo ${CMAKE_BINARY_DIR}/demo)
  add_test(NAME hpe.detect_skin_demo_frame
           COMMAND hpe detect ${_demo}/left/000012.pgm --skin ${CMAKE_BINARY_DIR}/face/demo12
                   --right ${_demo}/right/000012.pgm --colour ${_demo}/colour/000012.ppm --calib ${_demo}/calib.ini)
  set_tests_properties(hpe.detect_skin_demo_frame PROPERTIES
    PASS_REGULAR_EXPRESSION "depth check passed at 22[0-9][0-9] mm.*head 30[0-9],17[0-9],3[5-9],4[3-9] at 2[23][0-9][0-9] mm.*wrote .*demo12_head.png"
    LABELS cli)
  add_test(NAME hpe.detect_skin_needs_right_and_calib COMMAND hpe detect ${_demo}/left/000012.pgm --skin ${CMAKE_BINARY_DIR}/face/x)
  set_tests_properties(hpe.detect_skin_needs_right_and_calib PROPERTIES
    PASS_REGULAR_EXPRESSION "--skin needs --right FILE and --calib FILE" LABELS cli)
endif()
