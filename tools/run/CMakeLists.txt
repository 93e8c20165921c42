# hpe run: the main job, the engine pipeline frame by frame.
hpe_subcommand(run SOURCES run.cpp LIBS hpe_tools_common hpe_tools_calib hpe_tools_cascade hpe_hal_clock hpe_pipeline)
