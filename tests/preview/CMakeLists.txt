find_package(OpenCV REQUIRED COMPONENTS core imgcodecs)
facexfer_add_test(preview_tests LABELS "preview" SOURCES preview_test.cpp LIBS facexfer_preview ${OpenCV_LIBS})
target_include_directories(preview_tests SYSTEM PRIVATE ${OpenCV_INCLUDE_DIRS})
