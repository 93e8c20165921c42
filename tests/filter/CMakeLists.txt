# engine/filter: the fixed-point Kalman filter against its double reference,
# the looking-at-robot decision, and (host tools) the noise fit.
hpe_test(filter_test SOURCES kalman_test.cpp looking_test.cpp LIBS hpe_filter)
hpe_test(filter_fit_test SOURCES kalman_fit_test.cpp LIBS hpe_tools_common hpe_filter)
