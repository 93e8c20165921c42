# tools/lib/calib: SVS .ini parser, host remap maps, calibration files as blobs
# (used by hpe calib, hpe run, hpe detect and the tests). Plain C++, in the board build too.
hpe_tool_library(hpe_tools_calib
  SOURCES svs_ini.cpp remap.cpp calib_file.cpp
  LIBS hpe_tools_common hpe_stereo_rectify)
