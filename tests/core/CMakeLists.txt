hpe_test(core_test SOURCES
  blob_test.cpp
  containers_test.cpp
  crc32_test.cpp
  fixed_point_test.cpp
  heap_guard_test.cpp
  int_math_test.cpp
  prng_test.cpp
  rounding_test.cpp
  self_test_test.cpp)
