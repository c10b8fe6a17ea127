find_package(benchmark REQUIRED)
add_executable(bench_core bench_core.cpp)
target_link_libraries(bench_core PRIVATE facexfer_core benchmark::benchmark facexfer_warnings)
target_compile_definitions(bench_core PRIVATE FACEXFER_SHARED_DIR="${FACEXFER_SHARED_DIR}")
