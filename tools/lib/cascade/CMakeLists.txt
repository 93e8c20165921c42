# tools/lib/cascade: OpenCV Haar cascade XML -> the engine's integer cascade blob
# (used by hpe cascade, hpe run, hpe detect, the detector bench and the tests). The XML is read
# with pugixml (Debian's libpugixml-dev), required on the host; a board build without it reads
# cascade blobs only (and has no `hpe cascade`).
hpe_tool_library(hpe_tools_cascade
  SOURCES xml_reader.cpp haar_cascade.cpp
  LIBS hpe_tools_common hpe_face)
hpe_host_package(hpe_tools_cascade HPE_HAVE_PUGIXML pugixml pugixml::pugixml libpugixml-dev
  "this build reads cascade blobs only (no hpe cascade)")
# A board build's default cascade: the blob the host build makes (tools/cascade).
target_compile_definitions(hpe_tools_cascade PRIVATE
  HPE_DEFAULT_CASCADE_BLOB="${PROJECT_SOURCE_DIR}/build/host/cascades/frontalface_default.blob")
