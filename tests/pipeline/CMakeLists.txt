facexfer_add_test(pipeline_tests LABELS "pipeline" SOURCES pipeline_test.cpp batch_test.cpp LIBS facexfer_pipeline)
find_package(nlohmann_json 3 REQUIRED)
target_link_libraries(pipeline_tests PRIVATE nlohmann_json::nlohmann_json)
