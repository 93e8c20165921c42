# Head pose from the head's samples (thesis 2.4, 2.5): the 2x24x32 pattern,
# the int8 networks (scalar reference + SSE2 / AVX2 / NEON twins) and the
# model blob.
hpe_engine_library(hpe_pose SOURCES
  pattern.cpp
  mlp.cpp
  mlp_kernels_scalar.cpp
  mlp_kernels_sse2.cpp
  mlp_kernels_avx2.cpp
  mlp_kernels_neon.cpp
  pose_model.cpp
  model_self_test.cpp
  DEPS hpe_core)
# The scalar reference stays scalar (the twin the SIMD kernels are checked
# against, and what the benchmark compares with).
set_source_files_properties(mlp_kernels_scalar.cpp PROPERTIES COMPILE_OPTIONS "-fno-tree-vectorize")
