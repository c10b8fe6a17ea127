# The sources keep the layout of .clang-format (skipped where clang-format 14 is not installed).
find_program(FACEXFER_CLANG_FORMAT NAMES clang-format-14 clang-format)
if(FACEXFER_CLANG_FORMAT)
  file(GLOB_RECURSE FACEXFER_FORMATTED_SOURCES CONFIGURE_DEPENDS
       ${PROJECT_SOURCE_DIR}/src/*.cpp ${PROJECT_SOURCE_DIR}/src/*.h ${PROJECT_SOURCE_DIR}/render/*.cpp ${PROJECT_SOURCE_DIR}/render/*.h
       ${PROJECT_SOURCE_DIR}/detect/*.cpp ${PROJECT_SOURCE_DIR}/detect/*.h
       ${PROJECT_SOURCE_DIR}/fit/*.cpp ${PROJECT_SOURCE_DIR}/fit/*.h ${PROJECT_SOURCE_DIR}/tests/*.cpp ${PROJECT_SOURCE_DIR}/tests/*.h
       ${PROJECT_SOURCE_DIR}/benchmarks/*.cpp)
  add_test(NAME style.clang_format COMMAND ${FACEXFER_CLANG_FORMAT} --style=file --dry-run --Werror ${FACEXFER_FORMATTED_SOURCES})
  set_tests_properties(style.clang_format PROPERTIES LABELS "style")
endif()
