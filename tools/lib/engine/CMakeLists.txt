# tools/lib/engine: driving the engine pipeline as the board does (hpe run, hpe train, tests).
hpe_tool_library(hpe_tools_engine
  SOURCES engine_setup.cpp
  LIBS hpe_tools_common hpe_tools_calib hpe_tools_cascade hpe_pipeline hpe_hal_camera)
# Firmware-style (HPE_EMBED_ASSETS): the face cascade and a calibration
# compiled into the program (the pose model always is: tools/run), for boards
# without a writable file system.
if(HPE_EMBED_ASSETS)
  foreach(_f ${HPE_EMBED_CASCADE} ${HPE_EMBED_CALIB})
    if(NOT EXISTS ${_f})
      message(FATAL_ERROR "HPE_EMBED_ASSETS: ${_f} missing (the host build makes the defaults: "
                          "cmake --workflow --preset host, or set HPE_EMBED_CASCADE / HPE_EMBED_CALIB)")
    endif()
  endforeach()
  hpe_embedded_blob(hpe_tools_engine ${HPE_EMBED_CASCADE} kEmbeddedCascade)
  hpe_embedded_blob(hpe_tools_engine ${HPE_EMBED_CALIB} kEmbeddedCalibration)
  target_compile_definitions(hpe_tools_engine PRIVATE HPE_HAVE_EMBEDDED_ASSETS=1)
else()
  target_compile_definitions(hpe_tools_engine PRIVATE HPE_HAVE_EMBEDDED_ASSETS=0)
endif()
