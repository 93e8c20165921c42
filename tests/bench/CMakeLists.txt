# Benchmark programs (never run by ctest: speed is measured, not asserted).
find_package(benchmark QUIET)
if(benchmark_FOUND)
  add_executable(face_bench face_bench.cpp)
  target_link_libraries(face_bench PRIVATE hpe_face benchmark::benchmark)
  hpe_host_target(face_bench)
  set_target_properties(face_bench PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/tests)
endif()
