# hpe detect: the engine's Viola-Jones on a PGM/PPM image.
target_sources(hpe PRIVATE detect.cpp)
