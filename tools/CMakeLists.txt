# Host programs (float, heap, exceptions and Eigen allowed). One folder per
# subcommand of `hpe`; tools/common is shared.
execute_process(COMMAND git -C ${PROJECT_SOURCE_DIR} describe --always --dirty
                OUTPUT_VARIABLE HPE_GIT_DESCRIBE OUTPUT_STRIP_TRAILING_WHITESPACE ERROR_QUIET)
if(NOT HPE_GIT_DESCRIBE)
  set(HPE_GIT_DESCRIBE "unknown")
endif()

add_library(hpe_tools_common STATIC
  common/cli.cpp
  common/image_io.cpp
  common/dataset.cpp
  common/kalman_fit.cpp
  blob/blob_file.cpp)
target_link_libraries(hpe_tools_common PUBLIC hpe_core hpe_face hpe_filter)
target_include_directories(hpe_tools_common PUBLIC ${PROJECT_SOURCE_DIR})
target_compile_definitions(hpe_tools_common PUBLIC
  HPE_VERSION="${PROJECT_VERSION}+${HPE_GIT_DESCRIBE}")
hpe_host_target(hpe_tools_common)
# The pose model's exporter and describer (tools/common/pose_model.h).
add_library(hpe_tools_pose STATIC common/pose_model.cpp)
target_link_libraries(hpe_tools_pose PUBLIC hpe_tools_common hpe_pose)
# No fused multiply-add: the same networks give the same blob bytes on x86-64,
# aarch64 and armhf.
target_compile_options(hpe_tools_pose PRIVATE -ffp-contract=off)
hpe_host_target(hpe_tools_pose)
add_subdirectory(stereo)

set(HPE_HOST_TOOLS_ON 0)
if(HPE_HOST_TOOLS)
  set(HPE_HOST_TOOLS_ON 1)
endif()

add_executable(hpe
  hpe/main.cpp
  info/info.cpp
  blob/blob.cpp
  run/run.cpp
  stereo/stereo.cpp)
target_link_libraries(hpe PRIVATE hpe_tools_common hpe_tools_pose hpe_stereo_tools hpe_hal_board hpe_hal_clock hpe_pipeline)
target_compile_definitions(hpe PRIVATE
  HPE_BUILD_TYPE="${CMAKE_BUILD_TYPE}"
  HPE_COMPILER="${CMAKE_CXX_COMPILER_ID} ${CMAKE_CXX_COMPILER_VERSION}"
  HPE_BOARD_PROFILE_NAME="${HPE_BOARD_PROFILE}"
  HPE_HOST_TOOLS_ON=${HPE_HOST_TOOLS_ON})
hpe_host_target(hpe)
include(calib/calib.cmake)
add_subdirectory(cascade)
add_subdirectory(detect)
add_subdirectory(bench_detect)
if(HPE_HOST_TOOLS)
  add_subdirectory(synth)
  target_link_libraries(hpe PRIVATE hpe_synth)
  add_subdirectory(train)
  # hpe bench: hands over to the OpenCV benchmark programs built beside hpe.
  target_sources(hpe PRIVATE bench/bench.cpp)
endif()
