# Face finding (thesis 2.3, appendix B): integral images, fixed-point
# Viola-Jones cascade, multi-scale detection with grouping; the adaptive skin
# colour model, morphology, blobs, body-model head selection and the tracker
# that ties them together.
hpe_engine_library(hpe_face SOURCES
  cascade.cpp
  detect.cpp
  cascade_lanes_avx2.cpp
  cascade_lanes_neon.cpp
  detect_resize.cpp
  integral_image.cpp
  integral_image_neon.cpp
  skin_model.cpp
  pixel_kernels.cpp
  pixel_kernels_neon.cpp
  morphology.cpp
  blobs.cpp
  head_model.cpp
  neck.cpp
  depth_head.cpp
  face_tracker.cpp
  DEPS hpe_core)
