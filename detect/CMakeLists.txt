# facexfer_detect: landmark detection. The only target that sees OpenCV and dlib.
find_package(OpenCV REQUIRED COMPONENTS core imgproc objdetect)
find_package(dlib REQUIRED)

add_library(facexfer_detect STATIC dlib_face_model.cpp face_landmarks.cpp face_geometry.cpp geometric_landmarks.cpp landmark_backend.cpp)
facexfer_module(detect ${PROJECT_SOURCE_DIR})
target_link_libraries(facexfer_detect PUBLIC facexfer_render facexfer_core
                      PRIVATE ${OpenCV_LIBS} dlib::dlib $<BUILD_INTERFACE:facexfer_warnings>)
target_include_directories(facexfer_detect SYSTEM PRIVATE ${OpenCV_INCLUDE_DIRS})
