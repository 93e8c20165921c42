hpe_test(face_skin_test SOURCES skin_blob_test.cpp LIBS hpe_face_skin)
