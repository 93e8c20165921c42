# Face finding (thesis 2.3, appendix B): integral images, fixed-point
# Viola-Jones cascade, multi-scale detection with grouping. The skin model,
# morphology, blobs and head model join this library later.
hpe_engine_library(hpe_face SOURCES
  cascade.cpp
  detect.cpp
  detect_resize.cpp
  integral_image.cpp
  DEPS hpe_core)
