# Cross build for a 32-bit ARM board, hard-float ABI, NEON (Debian
# crossbuild-essential-armhf; Debian's armhf baseline is ARMv7-A + VFPv3-D16,
# the board flags below add NEON as on Cortex-A7/A8/A9/A53 boards).
set(CMAKE_SYSTEM_NAME Linux)
set(CMAKE_SYSTEM_PROCESSOR armv7l)
set(HPE_TRIPLE arm-linux-gnueabihf)
set(HPE_QEMU qemu-arm)
set(CMAKE_C_FLAGS_INIT "-march=armv7-a -mfpu=neon -mfloat-abi=hard")
set(CMAKE_CXX_FLAGS_INIT "-march=armv7-a -mfpu=neon -mfloat-abi=hard")
include(${CMAKE_CURRENT_LIST_DIR}/cmake/debian-cross.cmake)
