# tools/lib/sensor: the rendered camera's sensor model (Bayer GRBG mosaic, bilinear demosaic, noise),
# used by hpe synth and, as an independent oracle, by the camera-decode tests.
hpe_tool_library(hpe_tools_sensor SOURCES sensor.cpp)
