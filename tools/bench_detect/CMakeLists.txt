# hpe-bench-detect: the engine's cascade against OpenCV's CascadeClassifier
# (host only, needs Debian's libopencv-dev).
if(HPE_HOST_TOOLS)
  find_package(OpenCV QUIET COMPONENTS core imgproc objdetect imgcodecs)
  if(OpenCV_FOUND)
    add_executable(hpe-bench-detect bench_detect.cpp)
    target_link_libraries(hpe-bench-detect PRIVATE hpe_tools_cascade ${OpenCV_LIBS})
    target_include_directories(hpe-bench-detect SYSTEM PRIVATE ${OpenCV_INCLUDE_DIRS})
    target_compile_definitions(hpe-bench-detect PRIVATE HPE_DEFAULT_SHARED_DATA="${PROJECT_SOURCE_DIR}/../shared/data")
    hpe_host_target(hpe-bench-detect)
  else()
    message(STATUS "OpenCV not found: hpe-bench-detect not built")
  endif()
endif()
