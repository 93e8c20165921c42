# hpe detect: the engine's Viola-Jones (and --skin, the face stage) on one image.
hpe_subcommand(detect SOURCES detect.cpp LIBS hpe_tools_cascade hpe_tools_calib hpe_stereo hpe_face)
