# Unit tests of the plant's simulated arm: the [dynamics] model and the [plant] deviations, no I/O.
arm_add_gtest(arm_plant_tests
  SOURCES simulated_arm_model_test.cpp simulated_arm_delay_test.cpp simulated_arm_commands_test.cpp
          simulated_arm_measurement_test.cpp simulated_arm_impedance_test.cpp wall_obstacle_test.cpp jog_law_test.cpp
          plant_loop_watch_test.cpp
  LIBRARIES arm_plant_core armctl_jog)
target_compile_definitions(arm_plant_tests PRIVATE ARM_PHYSICAL_CONFIG="${PROJECT_SOURCE_DIR}/config/physical-arm.toml")
