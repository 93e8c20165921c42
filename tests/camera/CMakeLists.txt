# engine/camera: de-interlace, side-by-side, Bayer GRBG demosaic.
set(_camera_test_sources stereo_decode_test.cpp)
set(_camera_test_defs "")
if(HPE_HOST_TOOLS)
  # The renderer's own demosaic as a second oracle (host builds only).
  list(APPEND _camera_test_sources ${PROJECT_SOURCE_DIR}/tools/synth/sensor.cpp)
  set(_camera_test_defs HPE_CAMERA_TEST_SYNTH=1)
endif()
hpe_test(camera_test SOURCES ${_camera_test_sources} LIBS hpe_camera_decode)
target_compile_definitions(camera_test PRIVATE ${_camera_test_defs})
