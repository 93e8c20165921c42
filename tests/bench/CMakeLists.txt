# Google Benchmark programs (never run by ctest: speed is measured, not asserted), reachable as
# `hpe bench NAME` (tools/bench).
find_package(benchmark QUIET)
if(benchmark_FOUND AND HPE_BUILD_BENCHMARKS AND HPE_HOST_TOOLS)
  # Skin + closing + blobs + head, and the depth silhouette, per frame.
  hpe_bench_program(face SOURCES face_bench.cpp LIBS hpe_face benchmark::benchmark)
endif()
