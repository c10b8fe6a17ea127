find_package(OpenCV REQUIRED COMPONENTS core imgcodecs)
facexfer_add_test(detect_tests LABELS "detect" SOURCES face_geometry_test.cpp face_landmarks_test.cpp geometric_landmarks_test.cpp
                  surface_look_test.cpp LIBS facexfer_detect ${OpenCV_LIBS})
target_include_directories(detect_tests SYSTEM PRIVATE ${OpenCV_INCLUDE_DIRS})
# The review pictures, decoded back with OpenCV.
facexfer_add_test(preview_tests LABELS "preview" SOURCES preview_test.cpp LIBS facexfer_detect ${OpenCV_LIBS})
target_include_directories(preview_tests SYSTEM PRIVATE ${OpenCV_INCLUDE_DIRS})
