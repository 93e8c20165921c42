cmake_minimum_required(VERSION 3.25)
project(hpe VERSION 0.1.0 DESCRIPTION "Head pose from stereo: integer engine, HAL and host tools"
        LANGUAGES C CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
set(CMAKE_RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bin)
set(CMAKE_ARCHIVE_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/lib)

if(CMAKE_CROSSCOMPILING)
  set(_hpe_host_default OFF)
else()
  set(_hpe_host_default ON)
endif()
option(HPE_BUILD_TESTS "Build the GoogleTest suites" ON)
option(HPE_HOST_TOOLS "Build the host-only subcommands of hpe (float, Eigen, OpenCV)" ${_hpe_host_default})
option(HPE_SANITIZE "Build everything with AddressSanitizer + UndefinedBehaviorSanitizer" OFF)
option(HPE_BUILD_BENCHMARKS "Build the benchmark programs (need OpenCV / Google Benchmark)" ON)
option(HPE_FUZZ "Build the fuzz targets as libFuzzer binaries (clang)" OFF)
option(HPE_EMBED_ASSETS "Compile the face cascade and a calibration into hpe (firmware without a writable file system)" OFF)
set(HPE_EMBED_CASCADE "${PROJECT_SOURCE_DIR}/build/host/cascades/frontalface_default.blob" CACHE FILEPATH
    "HPE_EMBED_ASSETS: the cascade blob compiled in")
set(HPE_EMBED_CALIB "${PROJECT_SOURCE_DIR}/build/host/demo/calib.ini" CACHE FILEPATH
    "HPE_EMBED_ASSETS: the calibration compiled in (a blob from hpe calib, or SVS .ini text)")
set(HPE_BOARD_PROFILE "vga" CACHE STRING "Engine capacity profile: vga (640x480) or qvga (320x240)")
set_property(CACHE HPE_BOARD_PROFILE PROPERTY STRINGS vga qvga)

include(toolchains/cmake/hpe_build.cmake)

add_subdirectory(engine)
add_subdirectory(hal)
add_subdirectory(tools)
if(HPE_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
