# Shared part of the Debian cross toolchain files. Needs HPE_TRIPLE, HPE_QEMU.
set(CMAKE_C_COMPILER ${HPE_TRIPLE}-gcc)
set(CMAKE_CXX_COMPILER ${HPE_TRIPLE}-g++)
set(CMAKE_LIBRARY_ARCHITECTURE ${HPE_TRIPLE})

# Debian multiarch: target headers in /usr/include (+ /usr/include/${HPE_TRIPLE}),
# target libraries in /usr/lib/${HPE_TRIPLE}, the toolchain's own in /usr/${HPE_TRIPLE}.
set(CMAKE_FIND_ROOT_PATH /usr/${HPE_TRIPLE} /)
set(CMAKE_FIND_ROOT_PATH_MODE_PROGRAM NEVER)
set(CMAKE_FIND_ROOT_PATH_MODE_LIBRARY ONLY)
set(CMAKE_FIND_ROOT_PATH_MODE_INCLUDE BOTH)
set(CMAKE_FIND_ROOT_PATH_MODE_PACKAGE ONLY)

# pkg-config must see only the target's .pc files.
set(ENV{PKG_CONFIG_LIBDIR} /usr/lib/${HPE_TRIPLE}/pkgconfig:/usr/share/pkgconfig)
set(ENV{PKG_CONFIG_PATH} "")
set(ENV{PKG_CONFIG_SYSROOT_DIR} "")

find_program(HPE_QEMU_PATH ${HPE_QEMU})
if(HPE_QEMU_PATH)
  set(CMAKE_CROSSCOMPILING_EMULATOR ${HPE_QEMU_PATH} -L /usr/${HPE_TRIPLE})
else()
  message(WARNING "${HPE_QEMU} not found: cross-built tests cannot run (apt-get install qemu-user)")
endif()
