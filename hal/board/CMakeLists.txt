add_library(hpe_hal_board STATIC board_info.cpp)
target_link_libraries(hpe_hal_board PUBLIC hpe_core PRIVATE PkgConfig::LIBUSB PkgConfig::GPIOD)
hpe_host_target(hpe_hal_board)
target_include_directories(hpe_hal_board PUBLIC ${PROJECT_SOURCE_DIR})
