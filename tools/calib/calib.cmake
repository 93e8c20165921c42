# hpe calib (issue 4): SVS .ini parser, host remap maps, calibration blob writer
# and the subcommand itself (a library, so the tests can run RunCalib).
# Plain C++ (no host library), so it is built for the board too.
add_library(hpe_tools_calib STATIC calib/svs_ini.cpp calib/remap.cpp calib/calib.cpp calib/calib_file.cpp)
target_link_libraries(hpe_tools_calib PUBLIC hpe_tools_common hpe_stereo_rectify)
target_include_directories(hpe_tools_calib PUBLIC ${PROJECT_SOURCE_DIR})
hpe_host_target(hpe_tools_calib)
target_link_libraries(hpe PRIVATE hpe_tools_calib)
