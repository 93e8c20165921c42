# Skin colour model, morphology, blobs and head selection (thesis 2.3.3-2.3.4).
hpe_engine_library(hpe_face_skin SOURCES
  skin_model.cpp
  morphology.cpp
  blobs.cpp
  head_model.cpp
  face_tracker.cpp
  DEPS hpe_core)
