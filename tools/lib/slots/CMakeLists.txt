# tools/lib/slots: the A/B slots of hpe install, read by hpe run --state-dir.
hpe_tool_library(hpe_tools_slots SOURCES slots.cpp)
