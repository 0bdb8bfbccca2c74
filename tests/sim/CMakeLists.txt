# arm-sim: the scenario file's checks, and the batch run of the plant and controller nodes on memq://.
arm_add_gtest(arm_sim_tests
  SOURCES scenario_test.cpp batch_run_test.cpp
  LIBRARIES arm_sim_core arm_integration_support
  LABELS unit)
add_dependencies(arm_sim_tests arm-sim armctl)
target_compile_definitions(arm_sim_tests PRIVATE ARM_SIM_BIN="$<TARGET_FILE:arm-sim>"
  ARM_DEMO_SCENARIO="${PROJECT_SOURCE_DIR}/config/demo-scenario.toml"
  ARM_PHYSICAL_CONFIG="${PROJECT_SOURCE_DIR}/config/physical-arm.toml")
