add_library(hpe_hal_clock STATIC clock_posix.cpp clock_fake.cpp)
target_link_libraries(hpe_hal_clock PUBLIC hpe_core)
hpe_host_target(hpe_hal_clock)
target_include_directories(hpe_hal_clock PUBLIC ${PROJECT_SOURCE_DIR})
