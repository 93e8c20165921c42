# Rectification and the calibration blob parser (issue 4, rectification part).
hpe_engine_library(hpe_stereo_rectify SOURCES rectify.cpp remap_sse2.cpp remap_neon.cpp calibration.cpp DEPS hpe_core)
