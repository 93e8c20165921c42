# Cross build for a 64-bit ARM board (Debian crossbuild-essential-arm64).
# Target libraries come from Debian multiarch (-dev:arm64 packages); ctest runs
# the cross-built programs under qemu-user.
set(CMAKE_SYSTEM_NAME Linux)
set(CMAKE_SYSTEM_PROCESSOR aarch64)
set(HPE_TRIPLE aarch64-linux-gnu)
set(HPE_QEMU qemu-aarch64)
include(${CMAKE_CURRENT_LIST_DIR}/cmake/debian-cross.cmake)
