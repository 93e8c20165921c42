# hpe bench NAME: hands over to bin/hpe-bench-NAME (programs that link OpenCV or Google
# Benchmark, which hpe itself never links). A new bench: one hpe_bench_program() here or in its
# tests folder, one line in kBenches (bench.cpp).
hpe_subcommand(bench SOURCES bench.cpp)

if(HPE_BUILD_BENCHMARKS)
  find_package(OpenCV QUIET COMPONENTS core imgproc calib3d objdetect imgcodecs)
  if(OpenCV_FOUND)
    # Engine block matcher vs OpenCV StereoBM.
    hpe_bench_program(stereo SOURCES stereo_bench.cpp LIBS hpe_stereo_tools ${OpenCV_LIBS}
                      SYSTEM_INCLUDES ${OpenCV_INCLUDE_DIRS})
    # Engine Viola-Jones vs OpenCV CascadeClassifier.
    hpe_bench_program(detect SOURCES detect_bench.cpp LIBS hpe_tools_cascade ${OpenCV_LIBS}
                      SYSTEM_INCLUDES ${OpenCV_INCLUDE_DIRS})
  else()
    message(STATUS "OpenCV not found: hpe-bench-stereo and hpe-bench-detect are not built")
  endif()
endif()
