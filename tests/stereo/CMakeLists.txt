hpe_test(stereo_test SOURCES
  stereo_matcher_test.cpp
  block_match_kernels_test.cpp
  stereo_quality_test.cpp
  stereo_oracle_test.cpp
  reproject_test.cpp
  LIBS hpe_stereo hpe_stereo_tools)
include(rectify.cmake)
include(stereo_cli.cmake)
target_compile_definitions(stereo_test PRIVATE HPE_STEREO_ORACLE_SMALL=$<BOOL:${CMAKE_CROSSCOMPILING}>)
# Quality on the pairs no parameter was tuned on; StereoBM at equal settings where OpenCV is found.
hpe_test(stereo_heldout_test SOURCES stereo_heldout_test.cpp LIBS hpe_stereo hpe_stereo_tools)
find_package(OpenCV QUIET COMPONENTS core calib3d)
if(OpenCV_FOUND AND NOT CMAKE_CROSSCOMPILING)
  target_link_libraries(stereo_heldout_test PRIVATE ${OpenCV_LIBS})
  target_include_directories(stereo_heldout_test SYSTEM PRIVATE ${OpenCV_INCLUDE_DIRS})
  target_compile_definitions(stereo_heldout_test PRIVATE HPE_HELDOUT_OPENCV=1)
else()
  target_compile_definitions(stereo_heldout_test PRIVATE HPE_HELDOUT_OPENCV=0)
endif()
