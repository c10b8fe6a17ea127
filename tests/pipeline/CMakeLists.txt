find_package(nlohmann_json 3 REQUIRED)
facexfer_add_test(pipeline_tests LABELS "pipeline"
                  SOURCES face_template_test.cpp target_test.cpp batch_test.cpp compare_test.cpp scan_test.cpp
                          template_materials_test.cpp
                  LIBS facexfer_pipeline nlohmann_json::nlohmann_json)
