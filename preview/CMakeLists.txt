# facexfer_preview: every review picture (preview sheets, landmark overlays, depth images, the
# landmark comparison). OpenCV draws and encodes PNG here, privately; nothing else of it leaks.
find_package(OpenCV REQUIRED COMPONENTS core imgproc imgcodecs)

add_library(facexfer_preview STATIC drawing.cpp overlay.cpp preview_sheet.cpp comparison.cpp)
facexfer_module(preview ${PROJECT_SOURCE_DIR})
target_link_libraries(facexfer_preview PUBLIC facexfer_render facexfer_core PRIVATE ${OpenCV_LIBS} $<BUILD_INTERFACE:facexfer_warnings>)
target_include_directories(facexfer_preview SYSTEM PRIVATE ${OpenCV_INCLUDE_DIRS})
