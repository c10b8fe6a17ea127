find_package(nlohmann_json 3 REQUIRED)
facexfer_add_test(cli_tests LABELS "cli;io" SOURCES cli_test.cpp LIBS nlohmann_json::nlohmann_json)
target_compile_definitions(cli_tests PRIVATE FACEXFER_BINARY="$<TARGET_FILE:facexfer>"
                                            FACEXFER_TEST_CACHE="${CMAKE_CURRENT_BINARY_DIR}/template-cache"
                                            FACEXFER_TEST_DATA="${FACEXFER_SHARED_DIR}/data")
add_dependencies(cli_tests facexfer)
# A batch split into three shards run by GNU parallel and merged by `facexfer report`.
add_test(NAME cli.shards_with_gnu_parallel
         COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/shards_parallel_test.sh $<TARGET_FILE:facexfer> ${FACEXFER_SHARED_DIR})
set_tests_properties(cli.shards_with_gnu_parallel PROPERTIES LABELS "cli" TIMEOUT 600 SKIP_RETURN_CODE 77)
