# tools/lib/stereo: pair loading and bad-pixel rates around engine/stereo (used by
# hpe stereo, the stereo bench and the stereo tests).
hpe_tool_library(hpe_stereo_tools
  SOURCES stereo_eval.cpp
  LIBS hpe_stereo hpe_stereo_rectify hpe_tools_common)
