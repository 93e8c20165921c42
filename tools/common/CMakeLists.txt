# tools/common: what every subcommand shares (command line, image files, datasets, blob files,
# face-box matching).
hpe_tool_library(hpe_tools_common
  SOURCES cli.cpp image_io.cpp dataset.cpp blob_file.cpp
  LIBS hpe_core hpe_face)
target_compile_definitions(hpe_tools_common PUBLIC HPE_VERSION="${PROJECT_VERSION}+${HPE_GIT_DESCRIBE}")
