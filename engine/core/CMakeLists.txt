hpe_engine_library(hpe_core SOURCES
  blob.cpp
  cpu_features.cpp
  crc32.cpp
  geometry.cpp
  self_test.cpp
  status.cpp)
