# Stereo camera decode: de-interlace, side-by-side split, Bayer GRBG demosaic.
hpe_engine_library(hpe_camera_decode SOURCES stereo_decode.cpp DEPS hpe_core)
