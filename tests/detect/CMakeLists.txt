facexfer_add_test(detect_tests LABELS "detect" SOURCES face_landmarks_test.cpp geometric_landmarks_test.cpp LIBS facexfer_detect)
