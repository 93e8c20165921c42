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
