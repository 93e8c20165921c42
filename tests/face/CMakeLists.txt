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
  endif()
endif()
