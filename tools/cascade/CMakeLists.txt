# hpe cascade: OpenCV Haar XML -> integer cascade blob.
hpe_subcommand(cascade SOURCES cascade.cpp LIBS hpe_tools_cascade)

# OpenCV's frontal-face cascade as a blob, made at build time: build/<preset>/cascades. The board
# builds, which read no XML, take the host build's as their default cascade.
set(_frontal /usr/share/opencv4/haarcascades/haarcascade_frontalface_default.xml)
if(EXISTS ${_frontal})
  set(_blob ${CMAKE_BINARY_DIR}/cascades/frontalface_default.blob)
  add_custom_command(OUTPUT ${_blob}
    COMMAND ${CMAKE_COMMAND} -E make_directory ${CMAKE_BINARY_DIR}/cascades
    COMMAND hpe cascade ${_frontal} -o ${_blob}
    DEPENDS hpe ${_frontal}
    COMMENT "hpe cascade ${_frontal} -> ${_blob}")
  add_custom_target(cascade_blobs ALL DEPENDS ${_blob})
endif()
