# Head pose from the head's samples (thesis 2.4, 2.5): the 2x24x32 pattern and
# the int8 networks.
hpe_engine_library(hpe_pose SOURCES
  pattern.cpp
  DEPS hpe_core)
