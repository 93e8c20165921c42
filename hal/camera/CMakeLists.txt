# Frame sources: the interface, the fake, replay of recordings, the UVC/libusb camera; the pure
# payload parser / frame assembler (fuzzed) is its own library.
add_library(hpe_hal_uvc_payload STATIC uvc_payload.cpp)
hpe_host_target(hpe_hal_uvc_payload)
target_include_directories(hpe_hal_uvc_payload PUBLIC ${PROJECT_SOURCE_DIR})

add_library(hpe_hal_camera STATIC camera_status.cpp fake_camera.cpp replay_camera.cpp usb_camera.cpp)
target_link_libraries(hpe_hal_camera PUBLIC hpe_core hpe_camera_decode hpe_hal_clock hpe_hal_uvc_payload
                      PkgConfig::LIBUSB)
hpe_host_target(hpe_hal_camera)
target_include_directories(hpe_hal_camera PUBLIC ${PROJECT_SOURCE_DIR})
