# Micro-benchmarks of the hot paths (Google Benchmark, Debian's libbenchmark-dev). Run them with
#   build/bench/arm_hot_paths_bench
# ctest runs them once, briefly (label "bench"), so they keep compiling and running; it never judges the times.
add_executable(arm_hot_paths_bench hot_paths_bench.cpp)
target_link_libraries(arm_hot_paths_bench PRIVATE arm_controller_core arm::can benchmark::benchmark arm_warnings)
if(BUILD_TESTING)
  add_test(NAME bench.hot_paths_smoke COMMAND arm_hot_paths_bench --benchmark_min_time=0.001)
  set_tests_properties(bench.hot_paths_smoke PROPERTIES LABELS bench TIMEOUT 120)
endif()

# The estimation of identification on 60 s at 1 kHz: build/bench/arm_identify_bench
add_executable(arm_identify_bench identify_bench.cpp)
target_link_libraries(arm_identify_bench PRIVATE arm::identify benchmark::benchmark arm_warnings)
if(BUILD_TESTING)
  add_test(NAME bench.identify_smoke COMMAND arm_identify_bench --benchmark_min_time=0.001)
  set_tests_properties(bench.identify_smoke PROPERTIES LABELS bench TIMEOUT 120)
endif()
