# tools/lib/engine: driving the engine pipeline as the board does (hpe run, hpe train, tests).
hpe_tool_library(hpe_tools_engine
  SOURCES engine_setup.cpp
  LIBS hpe_tools_common hpe_tools_calib hpe_tools_cascade hpe_pipeline hpe_hal_camera)
