# hpe run: the main job, the engine pipeline frame by frame.
hpe_subcommand(run SOURCES run.cpp LIBS hpe_tools_common hpe_tools_board hpe_tools_slots hpe_tools_engine hpe_hal_clock hpe_hal_camera hpe_hal_gpio hpe_pipeline)
# The default pose model (made by hpe train, tools/train/README.md), linked into hpe as bytes.
set(HPE_DEFAULT_MODEL ${PROJECT_SOURCE_DIR}/tools/train/models/default_pose.blob)
if(EXISTS ${HPE_DEFAULT_MODEL})
  hpe_embedded_blob(hpe_cmd_run ${HPE_DEFAULT_MODEL} kDefaultPoseModel)
  target_compile_definitions(hpe_cmd_run PRIVATE HPE_HAVE_DEFAULT_MODEL=1)
else()
  target_compile_definitions(hpe_cmd_run PRIVATE HPE_HAVE_DEFAULT_MODEL=0)
endif()
