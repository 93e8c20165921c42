# GPIO outputs: status logic (pure), fake, libgpiod (v1 default; -DHPE_GPIOD_V2=ON for v2).
option(HPE_GPIOD_V2 "Build hal/gpio against the libgpiod v2 API" OFF)
add_library(hpe_hal_gpio STATIC status_indicator.cpp gpio.cpp gpio_gpiod.cpp)
target_link_libraries(hpe_hal_gpio PUBLIC hpe_core PRIVATE PkgConfig::GPIOD)
if(HPE_GPIOD_V2)
  target_compile_definitions(hpe_hal_gpio PRIVATE HPE_GPIOD_V2=1)
endif()
hpe_host_target(hpe_hal_gpio)
target_include_directories(hpe_hal_gpio PUBLIC ${PROJECT_SOURCE_DIR})
