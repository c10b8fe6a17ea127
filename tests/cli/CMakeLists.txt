facexfer_add_test(cli_tests LABELS "cli;io" SOURCES cli_test.cpp)
target_compile_definitions(cli_tests PRIVATE FACEXFER_BINARY="$<TARGET_FILE:facexfer>"
                                            FACEXFER_TEST_CACHE="${CMAKE_CURRENT_BINARY_DIR}/template-cache")
add_dependencies(cli_tests facexfer)
