# The zero-allocation test: each process's loop body under a counting allocator, on real LCM on loopback.
arm_add_gtest(arm_zero_allocation_tests
  SOURCES zero_allocation_test.cpp
  LIBRARIES arm_plant_core arm_controller_core arm_bridge_core arm_integration_support arm_allocation_counter
            armctl_excitation
  LABELS perf TIMEOUT 300)
# --realtime's both paths, realtime.mode auto (every thread's policy; the fallback when refused), armctl bench's
# JSON, and the controller's system calls per tick under strace: the real processes (label integration).
arm_add_gtest(arm_perf_integration_tests
  SOURCES realtime_test.cpp realtime_auto_test.cpp bench_smoke_test.cpp syscall_count_test.cpp
  LIBRARIES arm_integration_support nlohmann_json::nlohmann_json
  LABELS integration TIMEOUT 300)
add_dependencies(arm_perf_integration_tests arm-plant arm-controller armctl arm-sim)
target_compile_definitions(arm_perf_integration_tests PRIVATE ARM_SIM_BIN="$<TARGET_FILE:arm-sim>"
  ARM_DEMO_SCENARIO="${PROJECT_SOURCE_DIR}/config/demo-scenario.toml")
target_compile_definitions(arm_zero_allocation_tests PRIVATE ARM_PHYSICAL_CONFIG="${PROJECT_SOURCE_DIR}/config/physical-arm.toml")
# armctl bench --load's busy processes: started, normal scheduling, and none left behind.
arm_add_gtest(arm_bench_load_tests SOURCES bench_load_test.cpp LIBRARIES armctl_bench_load LABELS unit)
