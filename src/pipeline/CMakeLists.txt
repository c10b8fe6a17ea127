# facexfer_pipeline: template loading and the per-target pipeline over core, detect and fit.
find_package(nlohmann_json 3 REQUIRED)
add_library(facexfer_pipeline STATIC face_template.cpp fit_target.cpp batch.cpp compare.cpp batch_report.cpp viewer_page.cpp)
find_package(Threads REQUIRED)
target_include_directories(facexfer_pipeline PUBLIC ${CMAKE_SOURCE_DIR}/src ${CMAKE_SOURCE_DIR})
target_link_libraries(facexfer_pipeline PUBLIC facexfer_core facexfer_fit facexfer_detect
                      PRIVATE nlohmann_json::nlohmann_json Threads::Threads facexfer_warnings)
