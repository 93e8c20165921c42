# engine/camera: de-interlace, side-by-side, Bayer GRBG demosaic.
hpe_test(camera_test SOURCES stereo_decode_test.cpp LIBS hpe_camera_decode)
if(HPE_HOST_TOOLS)
  # The renderer's own demosaic (tools/lib/sensor) as a second oracle (host builds only).
  target_link_libraries(camera_test PRIVATE hpe_tools_sensor)
  target_compile_definitions(camera_test PRIVATE HPE_CAMERA_TEST_SYNTH=1)
endif()
