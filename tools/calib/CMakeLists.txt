# hpe calib: SVS .ini -> calibration blob; --check, --apply.
hpe_subcommand(calib SOURCES calib.cpp LIBS hpe_tools_calib)
