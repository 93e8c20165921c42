# hpe info: what this build is.
hpe_subcommand(info SOURCES info.cpp LIBS hpe_hal_board hpe_pipeline hpe_tools_engine)
target_compile_definitions(hpe_cmd_info PRIVATE
  HPE_BUILD_TYPE="${CMAKE_BUILD_TYPE}"
  HPE_COMPILER="${CMAKE_CXX_COMPILER_ID} ${CMAKE_CXX_COMPILER_VERSION}"
  HPE_BOARD_PROFILE_NAME="${HPE_BOARD_PROFILE}"
  HPE_DEFAULT_MODEL_BYTES=${HPE_DEFAULT_MODEL_BYTES})
