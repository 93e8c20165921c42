# hpe cascade: OpenCV Haar XML -> integer cascade blob. No host library needed,
# so it is in the board build too.
add_library(hpe_tools_cascade STATIC xml_reader.cpp haar_cascade.cpp)
target_link_libraries(hpe_tools_cascade PUBLIC hpe_tools_common hpe_face)
hpe_host_target(hpe_tools_cascade)
target_sources(hpe PRIVATE cascade.cpp)
target_link_libraries(hpe PRIVATE hpe_tools_cascade)
