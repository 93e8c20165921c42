# tools/lib/calib: SVS .ini parser, host remap maps, calibration files as blobs
# (used by hpe calib, hpe run, hpe detect and the tests). Plain C++, in the board build too.
hpe_tool_library(hpe_tools_calib
  SOURCES svs_ini.cpp remap.cpp calib_file.cpp
  LIBS hpe_tools_common hpe_stereo_rectify)
# The float geometry through Eigen (Debian's libeigen3-dev, header-only: in the board builds too).
find_package(Eigen3 3.3 CONFIG REQUIRED NO_MODULE)
target_link_libraries(hpe_tools_calib PRIVATE Eigen3::Eigen)
