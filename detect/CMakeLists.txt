# facexfer_detect: landmark detection and the review pictures (preview sheets, landmark overlays,
# depth images, the landmark comparison). The only target that sees OpenCV and dlib; both stay
# private (drawing.h, face_geometry.h are internal headers).
find_package(OpenCV REQUIRED COMPONENTS core imgproc imgcodecs objdetect)
find_package(dlib REQUIRED)

add_library(facexfer_detect STATIC dlib_face_model.cpp face_landmarks.cpp face_geometry.cpp geometric_landmarks.cpp
            landmark_backend.cpp surface_look.cpp drawing.cpp overlay.cpp preview_sheet.cpp comparison.cpp)
facexfer_module(detect ${PROJECT_SOURCE_DIR})
target_link_libraries(facexfer_detect PUBLIC facexfer_render facexfer_core
                      PRIVATE ${OpenCV_LIBS} dlib::dlib $<BUILD_INTERFACE:facexfer_warnings>)
target_include_directories(facexfer_detect SYSTEM PRIVATE ${OpenCV_INCLUDE_DIRS})
