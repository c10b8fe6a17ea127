# facexfer_pipeline: template loading, one target's compute and write, batch, comparison,
# landmarks, shard merge and the report page, over core, detect, preview and fit.
find_package(nlohmann_json 3 REQUIRED)
find_package(Threads REQUIRED)
add_library(facexfer_pipeline STATIC face_template.cpp review.cpp target.cpp target_outputs.cpp target_landmarks.cpp batch.cpp
            compare.cpp batch_report.cpp viewer_page.cpp template_materials.cpp visible_repair.cpp)
facexfer_module(pipeline ${PROJECT_SOURCE_DIR}/src)
target_link_libraries(facexfer_pipeline PUBLIC facexfer_core facexfer_fit facexfer_detect
                      PRIVATE nlohmann_json::nlohmann_json Threads::Threads $<BUILD_INTERFACE:facexfer_warnings>)
