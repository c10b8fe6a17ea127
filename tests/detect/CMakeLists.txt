facexfer_add_test(detect_tests LABELS "detect" SOURCES detect_test.cpp LIBS facexfer_detect)
