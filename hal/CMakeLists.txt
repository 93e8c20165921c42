# Devices, each an interface + real backend(s) + a fake. Depends on engine/core only.
find_package(PkgConfig REQUIRED)
pkg_check_modules(LIBUSB REQUIRED IMPORTED_TARGET libusb-1.0)
pkg_check_modules(GPIOD REQUIRED IMPORTED_TARGET libgpiod)

add_subdirectory(clock)
add_subdirectory(board)
add_subdirectory(camera)
add_subdirectory(gpio)
