# Benchmarks print figures; they are never timed assertions in the tests.
add_executable(damsph_bench damsph_bench.cpp)
target_link_libraries(damsph_bench PRIVATE damsph::core)
damsph_set_warnings(damsph_bench)

find_package(benchmark QUIET)
if(benchmark_FOUND)
  add_executable(damsph_micro_bench micro_bench.cpp)
  target_link_libraries(damsph_micro_bench PRIVATE damsph::core benchmark::benchmark)
endif()
