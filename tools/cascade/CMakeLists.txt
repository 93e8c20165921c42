# hpe cascade: OpenCV Haar XML -> integer cascade blob.
hpe_subcommand(cascade SOURCES cascade.cpp LIBS hpe_tools_cascade)
