# Fixed-point Kalman filter per head angle and the looking-at-robot decision
# (thesis 3.4.4, appendix C; issue 11).
hpe_engine_library(hpe_filter SOURCES kalman.cpp looking.cpp DEPS hpe_core)
