# libFuzzer targets (clang only): configure with CXX=clang++ -DFACEXFER_FUZZ=ON. See scripts/fuzz.sh.
foreach(target fuzz_obj fuzz_ply)
  add_executable(${target} ${target}.cpp)
  target_link_libraries(${target} PRIVATE facexfer_core)
  target_link_options(${target} PRIVATE -fsanitize=fuzzer)
endforeach()
