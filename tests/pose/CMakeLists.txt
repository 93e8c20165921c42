hpe_test(pose_test SOURCES
  pattern_test.cpp
  LIBS hpe_pose)
