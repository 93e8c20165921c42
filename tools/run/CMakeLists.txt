# hpe run: the main job, the engine pipeline frame by frame.
hpe_subcommand(run SOURCES run.cpp LIBS hpe_tools_common hpe_tools_board hpe_tools_slots hpe_tools_engine hpe_hal_clock hpe_hal_camera hpe_hal_gpio hpe_pipeline)
# The default pose model (tools/CMakeLists.txt), linked into hpe as bytes.
if(HPE_HAVE_DEFAULT_MODEL)
  hpe_embedded_blob(hpe_cmd_run ${HPE_DEFAULT_MODEL} kDefaultPoseModel)
endif()
target_compile_definitions(hpe_cmd_run PRIVATE HPE_HAVE_DEFAULT_MODEL=${HPE_HAVE_DEFAULT_MODEL})
