# libFuzzer targets (clang only: -fsanitize=fuzzer). Built with
# -DDAMSPH_FUZZ=ON and CMAKE_CXX_COMPILER=clang++, e.g. by scripts/ci-extra.sh;
# run as `build-fuzz/fuzz/fuzz_case_reader -max_total_time=60 CORPUS`.
foreach(name fuzz_case_reader fuzz_stl_reader)
  add_executable(${name} ${name}.cpp)
  target_link_libraries(${name} PRIVATE damsph::core)
  target_compile_options(${name} PRIVATE -fsanitize=fuzzer)
  target_link_options(${name} PRIVATE -fsanitize=fuzzer)
endforeach()
