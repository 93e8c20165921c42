# Rectification and the calibration blob parser (issue 4, rectification part).
hpe_engine_library(hpe_stereo_rectify SOURCES rectify.cpp calibration.cpp DEPS hpe_core)
