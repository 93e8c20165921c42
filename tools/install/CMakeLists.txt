# hpe install: a model, calibration or cascade into an A/B slot on the board, checked first; --rollback.
hpe_subcommand(install SOURCES install.cpp LIBS hpe_tools_slots hpe_tools_calib hpe_tools_cascade hpe_stereo hpe_face hpe_pose)
