# The per-frame engine that owns every stage's storage (DESIGN.md 5).
hpe_engine_library(hpe_pipeline SOURCES pipeline.cpp DEPS hpe_stereo hpe_stereo_rectify hpe_face hpe_pose hpe_filter hpe_core)
