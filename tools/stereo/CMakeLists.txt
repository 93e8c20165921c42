# hpe stereo: disparity of a pair -> PFM.
hpe_subcommand(stereo SOURCES stereo.cpp LIBS hpe_stereo_tools hpe_tools_calib)
