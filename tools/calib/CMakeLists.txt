# hpe calib: SVS .ini (or the camera's stored text) -> calibration blob; --check, --apply.
hpe_subcommand(calib SOURCES calib.cpp LIBS hpe_tools_calib hpe_tools_engine hpe_hal_camera)
