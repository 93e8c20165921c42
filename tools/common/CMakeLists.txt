# tools/common: what every subcommand shares (command line, image files, datasets, blob files,
# face-box matching).
hpe_tool_library(hpe_tools_common
  SOURCES cli.cpp image_io.cpp dataset.cpp blob_file.cpp kalman_fit.cpp
  LIBS hpe_core hpe_face hpe_filter hpe_hal_clock)
target_compile_definitions(hpe_tools_common PUBLIC HPE_VERSION="${PROJECT_VERSION}+${HPE_GIT_DESCRIBE}")
# PNG pictures through libpng: required on the host, optional in a board build (which then writes
# no PNG, saying so).
hpe_host_package(hpe_tools_common HPE_HAVE_PNG PNG PNG::PNG libpng-dev "this build writes no PNG pictures")
# The command line through CLI11 (Debian's libcli11-dev, header-only).
find_package(CLI11 CONFIG QUIET)
if(CLI11_FOUND)
  target_link_libraries(hpe_tools_common PRIVATE CLI11::CLI11)
else()
  find_path(HPE_CLI11_INCLUDE CLI/CLI.hpp)
  if(NOT HPE_CLI11_INCLUDE)
    message(FATAL_ERROR "CLI11 not found: install Debian's libcli11-dev (toolchains/setup-debian.sh)")
  endif()
  target_include_directories(hpe_tools_common SYSTEM PRIVATE ${HPE_CLI11_INCLUDE})
endif()
# The pose model's exporter and describer (pose_model.h). No fused multiply-add:
# the same networks give the same blob bytes on x86-64, aarch64 and armhf.
hpe_tool_library(hpe_tools_pose SOURCES pose_model.cpp LIBS hpe_tools_common hpe_pose)
target_compile_options(hpe_tools_pose PRIVATE -ffp-contract=off)
