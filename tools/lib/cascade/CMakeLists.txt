# tools/lib/cascade: OpenCV Haar cascade XML -> the engine's integer cascade blob
# (used by hpe cascade, hpe run, hpe detect, the detector bench and the tests).
hpe_tool_library(hpe_tools_cascade
  SOURCES xml_reader.cpp haar_cascade.cpp
  LIBS hpe_tools_common hpe_face)
