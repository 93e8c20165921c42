# Host helpers for the stereo engine (pair loading, bad-pixel rates), used by
# `hpe stereo`, the stereo tests and the OpenCV benchmark.
add_library(hpe_stereo_tools STATIC stereo_eval.cpp)
target_link_libraries(hpe_stereo_tools PUBLIC hpe_stereo hpe_stereo_rectify hpe_tools_common)
target_include_directories(hpe_stereo_tools PUBLIC ${PROJECT_SOURCE_DIR})
hpe_host_target(hpe_stereo_tools)

# hpe-stereo-bench: engine vs OpenCV StereoBM, only when OpenCV is installed.
find_package(OpenCV QUIET COMPONENTS core imgproc calib3d)
if(OpenCV_FOUND AND HPE_BUILD_BENCHMARKS)
  add_executable(hpe-stereo-bench bench_stereo.cpp)
  target_link_libraries(hpe-stereo-bench PRIVATE hpe_stereo_tools ${OpenCV_LIBS})
  target_include_directories(hpe-stereo-bench SYSTEM PRIVATE ${OpenCV_INCLUDE_DIRS})
  target_compile_definitions(hpe-stereo-bench PRIVATE HPE_SOURCE_DIR_FOR_BENCH="${PROJECT_SOURCE_DIR}")
  hpe_host_target(hpe-stereo-bench)
else()
  message(STATUS "OpenCV not found: hpe-stereo-bench (engine vs StereoBM) is not built")
endif()
