# tools/lib/cascade: OpenCV Haar cascade XML -> the engine's integer cascade blob
# (used by hpe cascade, hpe run, hpe detect, the detector bench and the tests). The XML is read
# with pugixml (Debian's libpugixml-dev), required on the host; a board build without it reads
# cascade blobs only (and has no `hpe cascade`).
hpe_tool_library(hpe_tools_cascade
  SOURCES xml_reader.cpp haar_cascade.cpp
  LIBS hpe_tools_common hpe_face)
find_package(pugixml CONFIG QUIET)
if(pugixml_FOUND)
  target_link_libraries(hpe_tools_cascade PRIVATE pugixml::pugixml)
  set(HPE_HAVE_PUGIXML 1 CACHE INTERNAL "pugixml found: cascade XML is read")
elseif(HPE_HOST_TOOLS)
  message(FATAL_ERROR "pugixml not found: install Debian's libpugixml-dev (toolchains/setup-debian.sh)")
else()
  message(STATUS "pugixml not found: this build reads cascade blobs only (no hpe cascade)")
  set(HPE_HAVE_PUGIXML 0 CACHE INTERNAL "pugixml found: cascade XML is read")
endif()
target_compile_definitions(hpe_tools_cascade PRIVATE HPE_HAVE_PUGIXML=${HPE_HAVE_PUGIXML})
# A board build's default cascade: the blob the host build makes (tools/cascade).
target_compile_definitions(hpe_tools_cascade PRIVATE
  HPE_DEFAULT_CASCADE_BLOB="${PROJECT_SOURCE_DIR}/build/host/cascades/frontalface_default.blob")
