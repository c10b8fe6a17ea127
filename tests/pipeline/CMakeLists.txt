find_package(nlohmann_json 3 REQUIRED)
facexfer_add_test(pipeline_tests LABELS "pipeline"
                  SOURCES face_template_test.cpp target_test.cpp batch_test.cpp compare_test.cpp scan_test.cpp
                          template_materials_test.cpp review_test.cpp visible_repair_test.cpp
                  LIBS facexfer_pipeline nlohmann_json::nlohmann_json)
# Low-resolution scans: two cases decimated to 2.5k vertices by benchmarks/make_lowres_bench.py,
# fitted by the binary and scored by ../shared/tools/score.py (see lowres_bench_test.py).
add_test(NAME pipeline.lowres_bench
         COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/lowres_bench_test.py $<TARGET_FILE:facexfer> ${FACEXFER_SHARED_DIR})
set_tests_properties(pipeline.lowres_bench PROPERTIES LABELS "pipeline" TIMEOUT 600 SKIP_RETURN_CODE 77)
