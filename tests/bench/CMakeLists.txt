# Benchmark programs (never run by ctest: speed is measured, not asserted).
find_package(benchmark QUIET)
if(benchmark_FOUND AND HPE_BUILD_BENCHMARKS)
  add_executable(face_bench face_bench.cpp)
  target_link_libraries(face_bench PRIVATE hpe_face benchmark::benchmark)
  hpe_host_target(face_bench)
  set_target_properties(face_bench PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/tests)
endif()

# hpe bench pose: int8 networks vs Eigen float (a plain program; needs Eigen),
# built as bin/hpe-pose-bench beside hpe (`hpe bench pose` hands over to it).
find_package(Eigen3 3.3 QUIET NO_MODULE)
if(Eigen3_FOUND AND HPE_BUILD_BENCHMARKS)
  add_executable(pose_bench pose_bench.cpp pose_bench_eigen.cpp)
  target_link_libraries(pose_bench PRIVATE hpe_pose hpe_tools_pose Eigen3::Eigen)
  hpe_host_target(pose_bench)
  set_target_properties(pose_bench PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bin OUTPUT_NAME hpe-pose-bench)
endif()

# The fixed-point Kalman filter against an Eigen float one (prints ratio=).
find_package(Eigen3 QUIET NO_MODULE)
if(benchmark_FOUND AND HPE_BUILD_BENCHMARKS AND HPE_HOST_TOOLS AND TARGET Eigen3::Eigen)
  add_executable(kalman_bench kalman_bench.cpp)
  target_link_libraries(kalman_bench PRIVATE hpe_filter benchmark::benchmark Eigen3::Eigen)
  hpe_host_target(kalman_bench)
  set_target_properties(kalman_bench PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/tests)
endif()
