# Google Benchmark programs (never run by ctest: speed is measured, not asserted), reachable as
# `hpe bench NAME` (tools/bench).
find_package(benchmark QUIET)
if(benchmark_FOUND AND HPE_BUILD_BENCHMARKS AND HPE_HOST_TOOLS)
  # Skin + closing + blobs + head, and the depth silhouette, per frame.
  hpe_bench_program(face SOURCES face_bench.cpp LIBS hpe_face benchmark::benchmark)
endif()
# The fixed-point Kalman filter against an Eigen float one (prints ratio=): bin/hpe-bench-kalman.
# hpe bench pose: int8 networks vs an Eigen float forward pass of each shape (a plain program).
find_package(Eigen3 3.3 QUIET NO_MODULE)
if(HPE_BUILD_BENCHMARKS AND HPE_HOST_TOOLS AND TARGET Eigen3::Eigen)
  if(benchmark_FOUND)
    hpe_bench_program(kalman SOURCES kalman_bench.cpp LIBS hpe_filter benchmark::benchmark Eigen3::Eigen)
  endif()
  hpe_bench_program(pose SOURCES pose_bench.cpp pose_bench_eigen.cpp LIBS hpe_pose hpe_tools_pose Eigen3::Eigen)
endif()

# hpe bench board on this cross build, under qemu (needs the host build's script and plugin).
if(CMAKE_CROSSCOMPILING AND HPE_QEMU_PATH AND HPE_TRIPLE)
  add_test(NAME bench.board_counts
           COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/board_bench_test.sh ${HPE_CROSS_TARGET} ${CMAKE_BINARY_DIR}
                   ${PROJECT_SOURCE_DIR} ${HPE_QEMU_PATH} /usr/${HPE_TRIPLE})
  set_tests_properties(bench.board_counts PROPERTIES LABELS bench SKIP_RETURN_CODE 77 TIMEOUT 300
                       PASS_REGULAR_EXPRESSION "\nPASS\n")
endif()
