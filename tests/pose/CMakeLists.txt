hpe_test(pose_test SOURCES
  pattern_test.cpp
  mlp_test.cpp
  pose_model_test.cpp
  LIBS hpe_pose hpe_tools_pose)
if(CMAKE_CROSSCOMPILING)
  target_compile_definitions(pose_test PRIVATE HPE_POSE_FEW_EPOCHS=1)
endif()
