# hal/: the camera (payload parser, fake, UVC over libusb against an emulated
# camera) and GPIO. The emulated-device tests need umockdev and run natively
# only (under qemu-user libusb discovery never returns; HAL-NOTES section 5).

# hal_test(NAME LABEL SOURCES ... LIBS ...): like hpe_test, with its own label.
function(hal_test name label)
  cmake_parse_arguments(ARG "" "" "SOURCES;LIBS" ${ARGN})
  add_executable(${name} ${ARG_SOURCES} $<TARGET_OBJECTS:hpe_heap_guard>)
  target_link_libraries(${name} PRIVATE hpe_test_support GTest::gtest_main ${ARG_LIBS})
  hpe_host_target(${name})
  set_target_properties(${name} PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/tests)
  gtest_discover_tests(${name} DISCOVERY_MODE PRE_TEST DISCOVERY_TIMEOUT 120
                       WORKING_DIRECTORY ${CMAKE_BINARY_DIR} PROPERTIES LABELS "${label}" TIMEOUT 120)
endfunction()

hal_test(hal_camera_test usb SOURCES uvc_payload_test.cpp fake_camera_test.cpp replay_camera_test.cpp LIBS hpe_hal_camera)

find_package(PkgConfig REQUIRED)
pkg_check_modules(UMOCKDEV IMPORTED_TARGET umockdev-1.0)
if(UMOCKDEV_FOUND AND NOT CMAKE_CROSSCOMPILING)
  # The emulated devices, for these tests and for an `hpe run --source usb`
  # test (link this and -lumockdev-preload as below).
  add_library(hpe_test_emulated_devices STATIC uvc_emulator.cpp gpiochip_emulator.cpp)
  target_link_libraries(hpe_test_emulated_devices PUBLIC PkgConfig::UMOCKDEV)
  target_include_directories(hpe_test_emulated_devices PUBLIC ${PROJECT_SOURCE_DIR})
  hpe_host_target(hpe_test_emulated_devices)
  hal_test(hal_usb_test usb SOURCES usb_camera_test.cpp LIBS hpe_hal_camera hpe_test_emulated_devices)
  # The preload library in the executable itself: no wrapper program needed.
  target_link_options(hal_usb_test PRIVATE -Wl,--no-as-needed -lumockdev-preload -Wl,--as-needed)
  if(HPE_HOST_TOOLS)
    # The renderer's demosaic as the oracle of the Bayer stream test.
    target_link_libraries(hal_usb_test PRIVATE hpe_tools_sensor)
    target_compile_definitions(hal_usb_test PRIVATE HPE_HAL_TEST_SYNTH=1)
  endif()
else()
  message(STATUS "umockdev-1.0 not found or cross-compiling: hal_usb_test not built")
endif()

# GPIO: logic and fake everywhere; the emulated gpiochip natively with umockdev.
if(UMOCKDEV_FOUND AND NOT CMAKE_CROSSCOMPILING)
  hal_test(hal_gpio_test gpio SOURCES gpio_test.cpp LIBS hpe_hal_gpio hpe_test_emulated_devices)
  target_compile_definitions(hal_gpio_test PRIVATE HPE_GPIO_TEST_UMOCKDEV=1)
  target_link_options(hal_gpio_test PRIVATE -Wl,--no-as-needed -lumockdev-preload -Wl,--as-needed)
else()
  hal_test(hal_gpio_test gpio SOURCES gpio_test.cpp LIBS hpe_hal_gpio)
endif()

# `hpe run` on the emulated devices (run_devices_test.cpp): the USB camera
# streaming rendered raw frames with an unplug and replug, and the GPIO lines.
if(UMOCKDEV_FOUND AND NOT CMAKE_CROSSCOMPILING AND HPE_HOST_TOOLS)
  foreach(_dev usb gpio)
    hal_test(hal_run_${_dev}_test ${_dev} SOURCES run_devices_test.cpp
             LIBS hpe_cmd_run hpe_cmd_synth hpe_cmd_calib hpe_cmd_install hpe_tools_slots hpe_test_emulated_devices)
    target_compile_definitions(hal_run_${_dev}_test PRIVATE HPE_TEST_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
      HPE_TEST_DEFAULT_MODEL="${PROJECT_SOURCE_DIR}/tools/train/models/default_pose.blob")
    string(TOUPPER ${_dev} _DEV)
    target_compile_definitions(hal_run_${_dev}_test PRIVATE HPE_RUN_TEST_${_DEV}=1)
    target_link_options(hal_run_${_dev}_test PRIVATE -Wl,--no-as-needed -lumockdev-preload -Wl,--as-needed)
  endforeach()
endif()
