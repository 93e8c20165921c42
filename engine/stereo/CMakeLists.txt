# Stereo matching (block_match_*, stereo_matcher, reproject) and rectification
# (rectify.cmake: hpe_stereo_rectify).
set(HPE_STEREO_SOURCES
  block_match_scalar.cpp
  block_match_sse2.cpp
  block_match_avx2.cpp
  block_match_neon.cpp
  stereo_matcher.cpp
  reproject.cpp)
hpe_engine_library(hpe_stereo SOURCES ${HPE_STEREO_SOURCES} DEPS hpe_core)
include(rectify.cmake)
# The scalar reference stays scalar: no auto-vectorisation (it is the twin the
# SIMD kernels are checked against, and the benchmarks compare against it).
set_source_files_properties(block_match_scalar.cpp PROPERTIES COMPILE_OPTIONS "-fno-tree-vectorize")
